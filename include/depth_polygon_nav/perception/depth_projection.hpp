// Depth image -> 2D obstacle points in the world frame (thesis 3.1.1-3.1.3): the inverse pinhole projection
// (eq. 3.9-3.11, with plumb_bob undistortion), the rigid transform into the world (eq. 3.13), and the height
// band h_min < z < h_max (eq. 3.14). Also the frame's view footprint on the ground, which the world model
// uses to forget what the camera now sees differently (FRA, thesis 3.1.6).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

/// A depth image without owning it: 16-bit millimetres (Kinect 16UC1) or 32-bit float metres (32FC1).
struct DepthView {
  enum class Encoding { kMillimetres16U, kMetres32F };
  Encoding encoding = Encoding::kMillimetres16U;
  int width = 0;
  int height = 0;
  const void* data = nullptr;
  size_t step = 0;  ///< bytes per row
};

struct DepthProjectionParams {
  double min_range = 0.5;          ///< m; nearer depths are dropped (the Kinect does not measure closer)
  double max_range = 3.5;          ///< m; the thesis found depths beyond this too inaccurate to keep
  double h_min = 0.05;             ///< m; points at or below are floor (eq. 3.14)
  double h_max = 1.5;              ///< m; points at or above pass over the robot (its height plus the head)
  int footprint_columns = 64;      ///< view footprint resolution: bearings sampled across the image width
  double footprint_margin = 0.05;  ///< m beyond a column's farthest return / nearest obstacle still seen
  /// Largest camera (width x height) a projector is built for: its per-pixel rays and point buffer are
  /// allocated from the camera info, so a bigger one is refused before anything is allocated (2048x2048).
  int max_image_pixels = 4194304;
  void validate() const;  ///< throws ParameterError naming the bad value
  /// min_range, max_range, h_min, h_max, footprint_columns, footprint_margin, max_image_pixels; missing keys
  /// keep the defaults above. Validated.
  static DepthProjectionParams from(const ParameterSource& source);
};

/// Where the camera saw the robot's height band in this frame: per bearing, the horizontal range interval
/// from the camera's ground point that was observed. The near end is where the lowest ray of the column
/// comes down to h_min (nearer, low obstacles pass under the view); the far end is the farthest valid
/// return of the column, but stops just behind its nearest in-band obstacle, so points hidden behind an
/// obstacle are not in view.
struct ViewFootprint {
  Point2 apex{0, 0};             ///< camera position projected on the ground
  double centre_bearing = 0.0;   ///< rad, world frame; bearings below are relative to it
  std::vector<double> bearings;  ///< increasing, relative to centre_bearing, one per sampled column
  std::vector<double> near;      ///< m, nearest observed horizontal range per bearing (may be inf)
  std::vector<double> far;       ///< m, farthest observed horizontal range per bearing (<= near: nothing)

  bool empty() const { return bearings.size() < 2; }
  /// True when p lies between two sampled bearings and within their interpolated [near, far] interval.
  bool contains(const Point2& p) const;
  /// The footprint as a polygon (near boundary, then far boundary reversed) for display.
  Points2 outline() const;
};

struct ProjectionCounts {
  size_t pixels = 0;   ///< all pixels of the image
  size_t valid = 0;    ///< finite depth inside [min_range, max_range]
  size_t in_band = 0;  ///< of those, inside the height band
};

struct ProjectionResult {
  Points2 points;  ///< world x, y of every in-band pixel, row-major image order
  ViewFootprint footprint;
  ProjectionCounts counts;
};

class DepthProjector {
 public:
  /// Throws InputError when the camera or the parameters are invalid, or the camera has more than
  /// max_image_pixels pixels (checked before any allocation).
  DepthProjector(const CameraModel& camera, const DepthProjectionParams& params = {});

  /// world_T_optical: the optical frame (x right, y down, z forward) in the world frame (z up).
  /// Throws InputError when the image size or encoding does not fit the camera.
  ProjectionResult project(const DepthView& depth, const Eigen::Isometry3d& world_T_optical) const;
  /// The same into `out`, reusing its storage (no allocation once it is large enough; storage left by a much
  /// larger earlier frame is released, so what is kept stays bounded by the current frame). One pass over
  /// the pixels, without a branch on their values; safe to call from several threads at once.
  void project(const DepthView& depth, const Eigen::Isometry3d& world_T_optical, ProjectionResult& out) const;

  const CameraModel& camera() const { return camera_; }
  const DepthProjectionParams& params() const { return params_; }
  /// The ray (x/z, y/z) of pixel (u, v); false when the distortion could not be inverted there to
  /// 0.01 px (such pixels are skipped, and `out` is NaN).
  bool ray(int u, int v, Eigen::Vector2d& out) const;

  /// The per-pixel loop is compiled twice: for SSE2, which every x86-64 CPU has, and for AVX2, used when
  /// the CPU has it. Both give the same points to the bit; tests switch to SSE2 to check that.
  bool usesAvx2() const { return avx2_; }
  void useSse2Only() { avx2_ = false; }

  /// Largest reprojection error (px) of an undistorted ray that is kept.
  static constexpr double kMaxUndistortionError = 0.01;

 private:
  /// Optical rays (z = 1) of a footprint bin's centre column at the principal row and at the lowest row.
  struct FootprintColumn {
    Eigen::Vector3d centre, low;
  };

  void requireFinite(float ray_x, float ray_y, size_t pixel) const;  ///< throws InputError naming the pixel
  /// Throws InputError when the image does not fit the camera or the pose is not finite (in float too).
  void checkFrame(const DepthView& depth, const Eigen::Isometry3d& world_T_optical) const;
  /// The frame's footprint from the per-column extremes the pixel loop left (squared ranges as rangeBits).
  void traceFootprint(const Eigen::Isometry3d& world_T_optical, const int32_t* far_sq_bits,
                      const int32_t* obstacle_sq_bits, ViewFootprint& fp) const;
  /// A bin's near end (m) seen along its lowest ray (world frame) from a camera at height origin_z.
  double nearEnd(const Eigen::Vector3d& low, double origin_z) const;
  /// A bin's far end (m) from its farthest valid and its nearest in-band squared range.
  double farEnd(float far_sq, float obstacle_sq) const;

  CameraModel camera_;
  DepthProjectionParams params_;
  bool avx2_ = false;
  /// Rays (x/z, y/z) in the optical frame, undistorted here once so project() only scales them by depth.
  /// A pinhole camera's rays are separable: ray_x_ per column, ray_y_ per row. A distorted camera's are per
  /// pixel, NaN where the distortion could not be inverted.
  std::vector<float> ray_x_, ray_y_;
  std::vector<int> bin_begin_;  ///< first column of each footprint bin, then the width
  std::vector<FootprintColumn> footprint_columns_;
};

}  // namespace depth_polygon_nav

// Ideal depth images of a scene by ray casting: per pixel the optical-frame z of the nearest surface (the
// Kinect reports z, not the range along the ray). Noise and dropouts come afterwards (kinect_error_model).
//
// Each shape is tested only on the pixels inside its projected bounding rectangle, and the floor plane in
// closed form, so a frame costs about the screen area the shapes cover rather than pixels x shapes.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/sim/scene.hpp"

namespace depth_polygon_nav::sim {

/// Label of a pixel that hit the floor; -1 = nothing within max_depth.
constexpr int kFloorLabel = -2;
constexpr int kNoHitLabel = -1;

struct IdealDepth {
  int width = 0, height = 0;
  std::vector<float> depth;        ///< m, optical z; +inf where nothing was hit
  std::vector<Material> material;  ///< of the surface hit
  std::vector<int> label;          ///< index into the Shapes rendered, kFloorLabel, or kNoHitLabel
};

class DepthRenderer {
 public:
  /// Throws InputError for an invalid camera. max_depth bounds the rays (m).
  explicit DepthRenderer(const CameraModel& camera, double max_depth = 20.0);

  /// world_T_optical: the optical frame (x right, y down, z forward) in the world (z up); floor at floor_z.
  void render(const Shapes& shapes, const Eigen::Isometry3d& world_T_optical, IdealDepth& out,
              double floor_z = 0.0) const;

  const CameraModel& camera() const { return camera_; }
  /// Off: every shape is tested at every pixel (the brute-force reference the benchmark compares with).
  void setCulling(bool on) { culling_ = on; }

 private:
  struct Rect {
    int u0, v0, u1, v1;  ///< inclusive-exclusive pixel bounds
  };
  Rect projectedBounds(const Shape& s, const Eigen::Isometry3d& optical_T_world) const;

  CameraModel camera_;
  double max_depth_;
  bool distorted_;
  bool culling_ = true;
  std::vector<float> ray_x_, ray_y_;  ///< per pixel x/z and y/z of the undistorted ray
};

}  // namespace depth_polygon_nav::sim

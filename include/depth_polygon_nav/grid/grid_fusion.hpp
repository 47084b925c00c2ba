// The thesis's robot integration (ch. 5.2, tables 5.3 and 5.4): a Kinect grid (m_lgmK) and a laser grid
// (m_lgmL) in one rolling window around the robot, fused into one grid (m_lgm) where a Kinect obstacle
// wins and otherwise the laser cell counts, and a virtual laser scan ray-cast in the fused grid, so a
// laser-based local planner also avoids what only the Kinect sees (table tops, overhangs, low boxes).
//
// Both sensors arrive already placed in the world at their own capture time: the Kinect as obstacle
// points + the view footprint of the frame (DepthProjector), the laser as a scan + its planar pose.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/grid/occupancy_grid.hpp"
#include "depth_polygon_nav/grid/planar_scan.hpp"
#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

struct GridFusionParams {
  double size_x = 10.0;      ///< m, window extent along world x
  double size_y = 10.0;      ///< m, along world y
  double resolution = 0.05;  ///< m per cell
  /// m; the window is moved to centre on the sensor once it is farther than this from the window centre
  /// (hysteresis, so the grids are not shifted every update).
  double recentre_distance = 1.0;
  LogOddsParams kinect;  ///< sensor model of the Kinect grid
  LogOddsParams laser;   ///< sensor model of the laser grid
  /// m; laser readings beyond it (and no-returns) only clear, up to it. 0: the scan's range_max.
  double laser_max_range = 0.0;
  /// Virtual scan: whether an unknown cell stops a beam like an obstacle (a cautious planner) or not.
  bool unknown_is_obstacle = false;

  GridWindow window() const;  ///< the window size in cells (origin 0)
  void validate() const;      ///< throws ParameterError naming the value
  /// Keys as the fields; the sensor models under "kinect/" and "laser/" (e.g. "laser/p_hit"). Validated.
  static GridFusionParams from(const ParameterSource& source);
};

/// The virtual scan's beams: every value left NaN is taken from the laser scan it is computed for, so by
/// default the virtual scan has the real one's geometry and can replace it beam for beam.
struct VirtualScanParams {
  double angle_min = kUnset, angle_max = kUnset, angle_increment = kUnset;  ///< rad
  double range_min = kUnset, range_max = kUnset;                            ///< m
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

  /// Keys "virtual_scan/angle_min" etc.; absent keys stay unset. Validated.
  static VirtualScanParams from(const ParameterSource& source);
  /// Throws ParameterError naming the value: infinite, increment <= 0, negative or crossed ranges/angles.
  void validate() const;
  /// The geometry for `laser` with its ranges sized to the beam count (filled with +inf). Throws InputError
  /// when the result is not a valid scan geometry.
  PlanarScan geometryFor(const PlanarScan& laser) const;
};

struct KinectUpdateCounts {
  size_t points = 0;          ///< finite points given
  size_t outside = 0;         ///< of those, outside the window (dropped)
  size_t occupied_cells = 0;  ///< cells that got a hit
  size_t cleared_cells = 0;   ///< cells of the footprint without a point, which got a miss
};

struct LaserUpdateCounts {
  size_t beams = 0;
  size_t hits = 0;        ///< beams that ended on an obstacle cell
  size_t clear_only = 0;  ///< no-returns and readings beyond laser_max_range
  size_t skipped = 0;     ///< NaN, too close (< range_min, -inf)
};

class GridFusion {
 public:
  /// Throws ParameterError for invalid parameters.
  explicit GridFusion(const GridFusionParams& params = {});

  /// getKinectObs: cells of the footprint are seen free, cells holding a point are seen occupied (a cell
  /// with points counts once per frame, whatever their number). Points are world x-y.
  KinectUpdateCounts addKinect(const Points2& points, const ViewFootprint& footprint);
  /// addScan: Bresenham from the laser's cell; free along each beam, occupied at its end cell. Throws
  /// InputError for an invalid scan geometry.
  LaserUpdateCounts addScan(const PlanarScan& scan, const ScanPose& laser);

  /// Table 5.3: per cell, occupied if the Kinect grid says so, else the laser grid's state. Row-major
  /// nav_msgs/OccupancyGrid data over window().
  const std::vector<int8_t>& fuse();
  const std::vector<int8_t>& fused() const { return fused_; }
  /// Where fused() lies: the window at the last fuse().
  const GridWindow& fusedWindow() const { return fused_window_; }

  /// Ray-casts the fused grid (call fuse() first) from `sensor`: `scan` brings the geometry and the beam
  /// count (ranges.size()); each range becomes the distance at which the beam enters the first occupied
  /// cell beyond range_min, or +inf when there is none within range_max (REP-117 no-return).
  void virtualScan(const ScanPose& sensor, PlanarScan& scan) const;

  const OccupancyGrid2D& kinectGrid() const { return kinect_; }
  const OccupancyGrid2D& laserGrid() const { return laser_; }
  const GridWindow& window() const { return kinect_.window(); }
  const GridFusionParams& params() const { return params_; }
  /// Moves every grid so that p is in the middle (also done by the updates, with hysteresis).
  void centreOn(const Point2& p);

 private:
  void follow(const Point2& sensor);

  GridFusionParams params_;
  OccupancyGrid2D kinect_, laser_;
  std::vector<int8_t> fused_;
  GridWindow fused_window_;
  std::vector<uint8_t> marked_;  ///< per cell, scratch: seen occupied in the current update
  std::vector<Cell> hits_;       ///< the marked cells, to apply and unmark
  bool placed_ = false;          ///< the window has been centred on a sensor once
};

}  // namespace depth_polygon_nav

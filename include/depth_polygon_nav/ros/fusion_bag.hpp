// Grid fusion over a recorded bag without a ROS master: what HeadTf + DepthToPoints + GridFusion do online,
// run on the bag's messages in stamp order (for `dpn fuse`, tests and offline evaluation).
//
// The bag holds /tf (world -> base_footprint), /tf_static (base_link -> laser), /joint_states (pan, tilt),
// the depth images with camera_info and the scan, as `dpn simulate` writes them. The head chain comes from
// RobotGeometry and the joint states, as HeadTf broadcasts it: the camera is placed at each image's stamp
// from the interpolated localization pose and the interpolated joints; the laser at each scan's stamp
// from tf. A sensor message whose pose cannot be interpolated (outside the recorded poses or joints) is
// dropped and counted, as online.
#pragma once

#include <functional>
#include <string>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/grid/grid_fusion.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"

namespace depth_polygon_nav::ros_conv {

struct FusionBagOptions {
  std::string scan_topic = "/scan";
  std::string depth_topic = "/camera/depth/image_raw";
  std::string camera_info_topic = "/camera/depth/camera_info";
  std::string joint_states_topic = "/joint_states";
  std::string fixed_frame = "odom";
  std::string footprint_frame = "base_footprint";
  std::string base_frame = "base_link";
  std::string pan_joint = "ptu_pan";
  std::string tilt_joint = "ptu_tilt";
  /// s; joint states farther apart than this around an image stamp do not place the camera
  double max_joint_gap = 0.2;
  RobotGeometry geometry;
  DepthProjectionParams projection;
  VirtualScanParams virtual_scan;
};

/// One scan as fused: the laser's planar pose at its stamp, the real and the virtual ranges.
struct FusedScan {
  double stamp = 0.0;  ///< s, ROS time
  ScanPose laser;
  PlanarScan real;
  PlanarScan virtual_scan;
};

struct FusionBagSummary {
  std::string laser_frame;
  size_t scans = 0, dropped_scans = 0;         ///< dropped: no laser pose at the stamp
  size_t depth_frames = 0, dropped_depth = 0;  ///< dropped: no camera pose or no camera_info
  double update_seconds = 0.0;                 ///< wall time in the grid updates, fusion and virtual scans together
};

/// Reads `path` and feeds `fusion`; on_scan (optional) gets every fused scan in stamp order. Throws
/// rosbag's exceptions / std::runtime_error for an unreadable bag, InputError for a bad parameter.
FusionBagSummary fuseBag(const std::string& path, const FusionBagOptions& options, GridFusion& fusion,
                         const std::function<void(const FusedScan&)>& on_scan = {});

}  // namespace depth_polygon_nav::ros_conv

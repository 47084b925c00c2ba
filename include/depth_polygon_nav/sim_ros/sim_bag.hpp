// Records a scripted simulation into a rosbag whose `rosbag play --clock` drives the pipeline.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "depth_polygon_nav/sim/script.hpp"
#include "depth_polygon_nav/sim/simulator.hpp"
#include "depth_polygon_nav/sim_ros/sim_messages.hpp"

namespace depth_polygon_nav::ros_conv {

struct SimBagOptions {
  std::string compression = "lz4";  ///< none | lz4 | bz2
  /// raw: sensor_msgs/Image on /camera/depth/image_raw; compressedDepth: sensor_msgs/CompressedImage (PNG,
  /// lossless) on /camera/depth/image_raw/compressedDepth, as a robot recording that transport writes.
  std::string depth_format = "raw";
  SimFrames frames;
  /// Called with every depth frame written (ROS time in s, 16UC1 mm row-major), e.g. to record it elsewhere.
  std::function<void(double stamp, const sim::Simulator& sim, const std::vector<uint16_t>& mm)> on_depth;
};

struct SimBagSummary {
  std::map<std::string, size_t> messages;  ///< per topic
  double begin = 0, end = 0;               ///< s, ROS time of the first and last message
  size_t collisions = 0;                   ///< scheduled poses at which the robot overlapped an obstacle
};

/// Runs `script` in `scene` and writes every message to `path`. Throws std::runtime_error (rosbag's
/// exceptions included) when the file cannot be written, InputError for an invalid script or config.
SimBagSummary writeSimulationBag(const sim::Scene& scene, const sim::Script& script, sim::SimulatorConfig config,
                                 const std::string& path, const SimBagOptions& options = {});

}  // namespace depth_polygon_nav::ros_conv

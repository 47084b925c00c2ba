// dpn fuse: grid fusion (thesis 5.2) over a bag -> the fused grid as a picture, real and virtual scans as JSON.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "depth_polygon_nav/io/grid_image.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/ros/fusion_bag.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

const char* kUsage =
    R"(usage: dpn fuse --bag F.bag [--out-grid grid.png] [--out-scan scans.json] [options]

Runs the Kinect + laser grid fusion over a bag as the HeadTf, DepthToPoints and GridFusion nodelets do online
(topics and frames as `dpn simulate` writes them) and writes the final fused grid and the virtual scans.
  --out-grid F.png       fused grid at the end, world +y up: free white, unknown grey, laser obstacles
                         black, obstacles only the Kinect found red
  --out-scan F.json      {"frame", "angle_min", "angle_increment", "range_min", "range_max",
                          "scans": [{"stamp", "laser": [x, y, yaw], "ranges": [...], "virtual": [...]}]}
                         (no-return ranges are null)
  --every N              keep every N-th scan in the JSON (1)
  --size-x M --size-y M --resolution M --recentre-distance M --laser-max-range M
                         grid window (10, 10, 0.05, 1.0, 0 = the scan's range_max)
  --unknown-is-obstacle  unknown cells stop virtual beams
  --h-min M --h-max M --max-range M   the Kinect's height band and depth range (0.05, 1.5, 3.5)
)";

nlohmann::json rangesJson(const std::vector<float>& r) {
  nlohmann::json a = nlohmann::json::array();
  for (float v : r) a.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json());
  return a;
}

int runFuse(const Args& args) {
  args.allowOnly({"bag", "out-grid", "out-scan", "every", "size-x", "size-y", "resolution", "recentre-distance",
                  "laser-max-range", "unknown-is-obstacle", "h-min", "h-max", "max-range"});
  const std::string bag = args.str("bag");
  if (!args.has("out-grid") && !args.has("out-scan")) throw UsageError("give --out-grid and/or --out-scan");
  const int every = args.integer("every", 1);
  if (every < 1) throw UsageError("--every must be >= 1");

  MapParameterSource grid_params;
  for (const char* key : {"size-x", "size-y", "resolution", "recentre-distance", "laser-max-range"}) {
    std::string name = key;
    std::replace(name.begin(), name.end(), '-', '_');
    if (args.has(key)) grid_params.set(name, args.str(key));
  }
  if (args.has("unknown-is-obstacle")) grid_params.set("unknown_is_obstacle", "true");
  ros_conv::FusionBagOptions options;
  options.projection.h_min = args.num("h-min", options.projection.h_min);
  options.projection.h_max = args.num("h-max", options.projection.h_max);
  options.projection.max_range = args.num("max-range", options.projection.max_range);
  std::unique_ptr<GridFusion> fusion;
  try {
    options.projection.validate();
    fusion = std::make_unique<GridFusion>(GridFusionParams::from(grid_params));
  } catch (const std::invalid_argument& e) {  // InputError, ParameterError
    throw UsageError(e.what());
  }

  nlohmann::json scans = nlohmann::json::array();
  size_t n = 0;
  nlohmann::json geometry;
  const auto summary = ros_conv::fuseBag(bag, options, *fusion, [&](const ros_conv::FusedScan& s) {
    if (geometry.is_null())
      geometry = {{"angle_min", s.real.angle_min},
                  {"angle_increment", s.real.angle_increment},
                  {"range_min", s.real.range_min},
                  {"range_max", s.real.range_max}};
    if (n++ % every) return;
    scans.push_back({{"stamp", s.stamp},
                     {"laser", {s.laser.origin.x(), s.laser.origin.y(), s.laser.yaw}},
                     {"ranges", rangesJson(s.real.ranges)},
                     {"virtual", rangesJson(s.virtual_scan.ranges)}});
  });
  if (summary.scans == summary.dropped_scans)
    throw std::runtime_error("no scan of '" + bag + "' could be placed in the world (" + std::to_string(summary.scans) +
                             " scans)");

  if (args.has("out-scan")) {
    nlohmann::json j = geometry;
    j["frame"] = summary.laser_frame;
    j["scans"] = std::move(scans);
    io::writeJson(args.str("out-scan"), j);
  }
  if (args.has("out-grid")) {
    std::vector<int8_t> laser;
    fusion->laserGrid().states(laser);
    io::writeGridImage(args.str("out-grid"), io::gridImage(fusion->fusedWindow(), fusion->fused(), &laser));
  }
  const size_t fused = summary.scans - summary.dropped_scans;
  std::cout << "fused " << fused << " scans (" << summary.dropped_scans << " without a pose) and "
            << summary.depth_frames - summary.dropped_depth << " depth frames (" << summary.dropped_depth
            << " dropped); grid updates + virtual scans " << 1e3 * summary.update_seconds / std::max<size_t>(1, fused)
            << " ms per scan\n";
  return 0;
}

}  // namespace

DPN_COMMAND_WITH_FLAGS("fuse", "Kinect + laser grid fusion over a bag -> fused grid and virtual scans", kUsage, runFuse,
                       {"unknown-is-obstacle"});

}  // namespace depth_polygon_nav::tools

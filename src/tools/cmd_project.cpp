// dpn project: one depth image -> 2D obstacle points in the world frame.
#include <chrono>
#include <iostream>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/common/pose.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/world_file.hpp"
#include "command.hpp"
#include "projection_options.hpp"

namespace depth_polygon_nav::tools {
namespace {

const char* kUsage =
    R"(usage: dpn project --depth FILE --camera-info FILE.yaml --camera-pose x,y,z,roll,pitch,yaw
                   [--h-min H] [--h-max H] [--min-range R] [--max-range R] --out points.json

Projects one depth image into 2D obstacle points of the world frame (metres).
  --depth        16-bit PNG/TIFF in millimetres, or 32-bit float TIFF in metres
  --camera-info  camera intrinsics in the ROS camera_calibration YAML format
  --camera-pose  the camera body frame (x forward, y left, z up) in the world frame (z up); angles in rad
  --h-min/--h-max  height band kept as obstacles, exclusive (default 0.05 / 1.5 m)
  --min-range/--max-range  depths kept (default 0.5 / 3.5 m)
  --out          {"frame": "world", "points": [[x, y], ...], "counts": {...}, "footprint": [[x, y], ...],
                  "view_footprint": {...}, "time_ms": T}; footprint is the view footprint's outline,
                  view_footprint the footprint itself as `dpn world-model --frames DIR` reads it
)";

int runProject(const Args& args) {
  std::set<std::string> known{"depth", "camera-info", "camera-pose", "out"};
  known.insert(projectionOptions().begin(), projectionOptions().end());
  args.allowOnly(known);
  const std::string out_path = args.str("out");
  const std::vector<double> pose = args.list("camera-pose", 6);
  const DepthProjectionParams params = projectionParams(args);
  const CameraModel camera = io::readCameraInfoYaml(args.str("camera-info"));
  const cv::Mat depth = io::readDepthImage(args.str("depth"));

  const Eigen::Isometry3d world_T_optical =
      poseFromXyzRpy(pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]) * RobotGeometry::cameraLinkToOptical();
  const DepthProjector projector(camera, params);
  const auto t0 = std::chrono::steady_clock::now();
  const ProjectionResult result = projector.project(io::depthView(depth), world_T_optical);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json j;
  j["frame"] = "world";
  j["points"] = io::pointsToJson(result.points);
  j["counts"] = {{"pixels", result.counts.pixels}, {"valid", result.counts.valid}, {"in_band", result.counts.in_band}};
  j["footprint"] = io::pointsToJson(result.footprint.outline());
  j["view_footprint"] = io::footprintToJson(result.footprint);  // what `dpn world-model --frames` reads
  j["time_ms"] = ms;
  io::writeJson(out_path, j);
  std::cout << "projected " << result.counts.pixels << " pixels: " << result.counts.valid << " valid, "
            << result.counts.in_band << " in the height band -> " << out_path << "\n";
  return 0;
}

}  // namespace

DPN_COMMAND("project", "depth image -> 2D obstacle points in the world frame", kUsage, runProject);

}  // namespace depth_polygon_nav::tools

// dpn render: one Kinect frame of a simulated scene, as files dpn project reads.
#include <cmath>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/sim/depth_renderer.hpp"
#include "depth_polygon_nav/sim/kinect_error_model.hpp"
#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

const char* kUsage =
    R"(usage: dpn render --scene S.yaml --robot x,y,yaw_deg [--pan DEG] [--tilt DEG] [--time T] [--seed N]
                  --depth OUT.png --camera-info OUT.yaml [--pose-out OUT.txt]

Renders one 640x480 Kinect depth frame (16-bit PNG, millimetres, with the Kinect's error model) seen by the
thesis robot standing at x, y (m) facing yaw_deg, its head at pan/tilt (degrees, as the pan/tilt unit
reports them: tilt positive looks down, the 8 degree tilt offset is added). Writes the camera intrinsics
and, with --pose-out, the camera body pose "x,y,z,roll,pitch,yaw" as dpn project --camera-pose takes it.
)";

int runRender(const Args& args) {
  args.allowOnly({"scene", "robot", "pan", "tilt", "time", "seed", "depth", "camera-info", "pose-out"});
  constexpr double kDeg = M_PI / 180.0;
  const std::vector<double> robot = args.list("robot", 3);
  const double pan = args.num("pan", 0.0) * kDeg, tilt = args.num("tilt", 25.0) * kDeg;
  const std::string depth_path = args.str("depth"), info_path = args.str("camera-info");
  const sim::Scene scene = io::loadScene(args.str("scene"));

  const RobotGeometry head;
  Eigen::Isometry3d world_T_footprint = Eigen::Isometry3d::Identity();
  world_T_footprint.translation() = Eigen::Vector3d(robot[0], robot[1], 0.0);
  world_T_footprint.linear() = Eigen::AngleAxisd(robot[2] * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Isometry3d world_T_body = world_T_footprint * head.baseFootprintToBaseLink() * head.baseLinkToPtuBase() *
                                         head.ptuBaseToPtuLink(pan, tilt) * head.ptuLinkToCameraLink();
  const CameraModel camera = CameraModel::kinect();
  const sim::DepthRenderer renderer(camera);
  sim::IdealDepth ideal;
  renderer.render(scene.shapesAt(args.num("time", 0.0)), world_T_body * RobotGeometry::cameraLinkToOptical(), ideal);
  std::mt19937 rng(static_cast<unsigned>(args.integer("seed", 1)));
  std::vector<uint16_t> mm;
  sim::KinectErrorModel().apply(ideal, rng, mm);

  cv::Mat image(camera.height, camera.width, CV_16UC1, mm.data());
  if (!cv::imwrite(depth_path, image)) throw io::FileError("cannot write '" + depth_path + "'");
  io::writeCameraInfoYaml(info_path, camera);
  const Eigen::Vector3d t = world_T_body.translation();
  const Eigen::Matrix3d R = world_T_body.linear();
  // REP-103 roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2)), yaw = std::atan2(R(1, 0), R(0, 0));
  char pose[256];
  std::snprintf(pose, sizeof pose, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", t.x(), t.y(), t.z(), roll, pitch, yaw);
  if (args.has("pose-out")) io::writeTextAtomically(args.str("pose-out"), std::string(pose) + "\n");
  std::cout << "rendered " << camera.width << "x" << camera.height << " frame -> " << depth_path << "; camera pose "
            << pose << "\n";
  return 0;
}

}  // namespace

DPN_COMMAND("render", "one simulated Kinect depth frame as files dpn project reads", kUsage, runRender);

}  // namespace depth_polygon_nav::tools

// Benchmark input: real Kinect frames of test/data/real/tum_fr1_xyz (TUM RGB-D fr1/xyz, a handheld Kinect over
// a desk; see its README). Each frame is 640x480 uint16 at 5000 units per metre; it is turned into the 16UC1
// millimetres a Kinect driver publishes (rounded), with its motion-capture pose (interpolated at the frame's
// stamp) as world_T_optical. The mocap world's z is up within about 2 degrees, its floor near z = 0, the desk
// top at about 0.76 m.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/world/world_model.hpp"

namespace depth_polygon_nav::bench {

struct RealFrame {
  CameraModel camera;
  Eigen::Isometry3d world_T_optical = Eigen::Isometry3d::Identity();
  std::vector<uint16_t> millimetres;  ///< row-major, 0 = no return

  DepthView view() const {
    DepthView v;
    v.width = camera.width;
    v.height = camera.height;
    v.step = static_cast<size_t>(camera.width) * sizeof(uint16_t);
    v.data = millimetres.data();
    return v;
  }
};

inline std::string realDataDir() { return std::string(DPN_SOURCE_DIR) + "/test/data/real/tum_fr1_xyz/"; }

/// Lines of a TUM text file that are not comments, split into words.
inline std::vector<std::vector<std::string>> tumRecords(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string s; words >> s;) w.push_back(s);
    if (!w.empty()) out.push_back(w);
  }
  return out;
}

/// The mocap pose at `stamp`, interpolated between the two records around it (slerp for the rotation).
inline Eigen::Isometry3d tumPoseAt(double stamp) {
  static const std::vector<std::vector<std::string>> records = tumRecords(realDataDir() + "groundtruth.txt");
  auto pose = [](const std::vector<std::string>& r) {
    if (r.size() != 8) throw std::runtime_error("groundtruth.txt: a record without 8 fields");
    Eigen::Quaterniond q(std::stod(r[7]), std::stod(r[4]), std::stod(r[5]), std::stod(r[6]));
    return std::make_pair(Eigen::Vector3d(std::stod(r[1]), std::stod(r[2]), std::stod(r[3])), q.normalized());
  };
  for (size_t i = 1; i < records.size(); ++i) {
    const double t0 = std::stod(records[i - 1][0]), t1 = std::stod(records[i][0]);
    if (stamp < t0 || stamp > t1) continue;
    const double a = t1 > t0 ? (stamp - t0) / (t1 - t0) : 0.0;
    const auto [p0, q0] = pose(records[i - 1]);
    const auto [p1, q1] = pose(records[i]);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = q0.slerp(a, q1).toRotationMatrix();
    t.translation() = (1 - a) * p0 + a * p1;
    return t;
  }
  throw std::runtime_error("groundtruth.txt has no pose at " + std::to_string(stamp));
}

/// Frame `index` (0-based, in depth.txt's order), cached.
inline const RealFrame& realFrame(size_t index) {
  static std::map<size_t, RealFrame> cache;
  auto it = cache.find(index);
  if (it != cache.end()) return it->second;
  static const std::vector<std::vector<std::string>> frames = tumRecords(realDataDir() + "depth.txt");
  if (index >= frames.size()) throw std::runtime_error("depth.txt has no frame " + std::to_string(index));
  RealFrame f;
  f.camera.width = 640;
  f.camera.height = 480;
  f.camera.fx = f.camera.fy = 525.0;
  f.camera.cx = 319.5;
  f.camera.cy = 239.5;
  const cv::Mat depth = io::readDepthImage(realDataDir() + frames[index][1]);
  if (depth.type() != CV_16UC1 || depth.cols != f.camera.width || depth.rows != f.camera.height)
    throw std::runtime_error(frames[index][1] + " is not a 640x480 uint16 image");
  f.millimetres.resize(static_cast<size_t>(depth.cols) * depth.rows);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)  // 5000 units per metre: 5 units per millimetre
      f.millimetres[static_cast<size_t>(v) * depth.cols + u] =
          static_cast<uint16_t>((depth.at<uint16_t>(v, u) + 2) / 5);
  f.world_T_optical = tumPoseAt(std::stod(frames[index][0]));
  return cache.emplace(index, std::move(f)).first->second;
}

/// The shipped projection settings (config/depth_front_end.yaml: 0.5-3.5 m, band 0.05-1.5 m), or the same over a
/// wide range (0.5-10 m), as a robot that keeps everything the Kinect returns would run it.
inline DepthProjectionParams realBand(bool wide) {
  DepthProjectionParams p;
  if (wide) p.max_range = 10.0;
  return p;
}

/// The world points after real frames 0, stride, 2 stride, ... projected with `params`, accumulated by the shipped
/// world model (FRA at 1 cm, 10 m window around the camera's ground point) until it holds at least `points` (or
/// the frames run out), rounded to float as world_points carries them.
inline Points2 realWorldPoints(const DepthProjectionParams& params, size_t points, int stride = 4) {
  static const size_t frames = tumRecords(realDataDir() + "depth.txt").size();
  WorldModel world{WorldModelParams{}};
  const DepthProjector projector(realFrame(0).camera, params);
  ProjectionResult r;
  for (size_t k = 0; k < frames && world.size() < points; k += static_cast<size_t>(stride)) {
    const RealFrame& f = realFrame(k);
    projector.project(f.view(), f.world_T_optical, r);
    const Eigen::Vector3d c = f.world_T_optical.translation();
    world.update(r.points, r.footprint, Point2(c.x(), c.y()));
  }
  Points2 out;
  out.reserve(world.size());
  for (const auto& p : world.points()) out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return out;
}

/// Every in-band point of real frame `index` as the projector gives them (not deduplicated), rounded to float.
inline Points2 realFramePoints(const DepthProjectionParams& params, size_t index = 0) {
  const RealFrame& f = realFrame(index);
  const ProjectionResult r = DepthProjector(f.camera, params).project(f.view(), f.world_T_optical);
  Points2 out;
  out.reserve(r.points.size());
  for (const auto& p : r.points) out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  return out;
}

}  // namespace depth_polygon_nav::bench

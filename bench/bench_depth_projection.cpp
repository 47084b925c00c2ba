// One 640x480 Kinect frame, depth -> 2D obstacle points in the world frame, against the chain a ROS user
// composes today: depth_image_proc's point_cloud_xyz conversion, pcl::transformPointCloud into the world
// frame, then pcl::PassThrough on z for the height band (it does less than ours: no range limits, no view
// footprint). Each frame is run by ours (AVX2 where the CPU has it), ours_sse2 (the x86-64 baseline build of
// the same loop) and the chain:
//   Project640x480          a clean ray-cast room (no noise, no holes: every branch predictable)
//   Project640x480Kinect    the bundled thesis-room frame (test/data/kinect_frame): the simulator's Kinect
//                           error model, with disparity noise, quantisation and no-return holes
//   Project640x480Holes     that frame with 20% of the pixels knocked out at random and 5% speckle (random
//                           depths), so no data-dependent branch could be predicted
//   Project640x480Holes32F  the same in 32FC1 metres with NaN holes
//   Project640x480Real      a real Kinect frame (test/data/real/tum_fr1_xyz, real_frames.hpp) with the shipped
//                           settings (0.5-3.5 m, band 0.05-1.5 m): a desk seen from above, 75% of the pixels in band
//   Project640x480RealWide  the same frame kept over a wide range (0.5-10 m)
// ReadFrame640x480__sum_uint16 only reads the 614 KB frame (from cache, as the projections do): the floor.
// per_pixel is CPU time per pixel.
#include <benchmark/benchmark.h>
#include <depth_image_proc/depth_conversions.h>
#include <image_geometry/pinhole_camera_model.h>
#include <pcl/common/transforms.h>
#include <pcl/filters/passthrough.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

#include "depth_polygon_nav/common/pose.hpp"
#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "real_frames.hpp"

using namespace depth_polygon_nav;

namespace {

struct Frame {
  CameraModel camera = CameraModel::kinect();
  Eigen::Isometry3d world_T_optical;
  sensor_msgs::ImagePtr image = boost::make_shared<sensor_msgs::Image>();
  sensor_msgs::CameraInfo info;
  DepthProjectionParams params;  ///< range and band of ours; the chain's pass-through keeps the same band
};

void setImage(Frame& f, const std::string& encoding, size_t bytes_per_pixel) {
  f.image->width = f.camera.width;
  f.image->height = f.camera.height;
  f.image->encoding = encoding;
  f.image->step = bytes_per_pixel * f.camera.width;
  f.image->data.resize(f.image->step * f.camera.height);
  const CameraModel& c = f.camera;
  f.info.width = c.width;
  f.info.height = c.height;
  f.info.distortion_model = "plumb_bob";
  f.info.D.assign(5, 0.0);
  f.info.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  f.info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  f.info.P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
}

uint16_t* millimetres(Frame& f) { return reinterpret_cast<uint16_t*>(f.image->data.data()); }

/// The thesis head looking 20 degrees (reported) down into a room: floor, a wall 3 m ahead, a box and a
/// table top, ray-cast with the Kinect's millimetre output.
const Frame& syntheticFrame() {
  static Frame f = [] {
    Frame f;
    const RobotGeometry head;
    f.world_T_optical = head.opticalInFootprint(0.0, 20 * M_PI / 180);
    setImage(f, "16UC1", 2);
    const CameraModel& c = f.camera;
    uint16_t* px = millimetres(f);
    const Eigen::Vector3d o = f.world_T_optical.translation();
    for (int v = 0; v < c.height; ++v)
      for (int u = 0; u < c.width; ++u) {
        const Eigen::Vector3d d = f.world_T_optical.linear() * Eigen::Vector3d((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1);
        double t = d.z() < 0 ? -o.z() / d.z() : 1e9;            // floor
        if (d.x() > 0) t = std::min(t, (3.0 - o.x()) / d.x());  // wall
        const double tb = (1.5 - o.x()) / d.x();                // box front face at x = 1.5
        const Eigen::Vector3d pb = o + tb * d;
        if (tb > 0 && std::abs(pb.y() + 0.4) < 0.3 && pb.z() < 0.6) t = std::min(t, tb);
        const double tt = (0.75 - o.z()) / d.z();  // table top at 0.75 m
        const Eigen::Vector3d pt = o + tt * d;
        if (tt > 0 && pt.x() > 1.8 && pt.x() < 2.6 && pt.y() > 0.1 && pt.y() < 1.0) t = std::min(t, tt);
        px[v * c.width + u] = t < 6.0 ? static_cast<uint16_t>(std::lround(t * 1000)) : 0;
      }
    return f;
  }();
  return f;
}

/// test/data/kinect_frame of the package: the simulated thesis room through the Kinect error model.
const Frame& kinectFrame() {
  static Frame f = [] {
    const std::string dir = std::string(DPN_SOURCE_DIR) + "/test/data/kinect_frame/";
    Frame f;
    f.camera = io::readCameraInfoYaml(dir + "camera_info.yaml");
    const cv::Mat depth = io::readDepthImage(dir + "depth.png");
    if (depth.type() != CV_16UC1 || depth.cols != f.camera.width || depth.rows != f.camera.height)
      throw std::runtime_error(dir + "depth.png does not fit its camera_info.yaml");
    std::ifstream pose_file(dir + "camera_pose.txt");
    double p[6];
    char comma;
    pose_file >> p[0] >> comma >> p[1] >> comma >> p[2] >> comma >> p[3] >> comma >> p[4] >> comma >> p[5];
    if (!pose_file) throw std::runtime_error("cannot read " + dir + "camera_pose.txt");
    f.world_T_optical = poseFromXyzRpy(p[0], p[1], p[2], p[3], p[4], p[5]) * RobotGeometry::cameraLinkToOptical();
    setImage(f, "16UC1", 2);
    for (int v = 0; v < depth.rows; ++v)
      std::memcpy(millimetres(f) + static_cast<size_t>(v) * depth.cols, depth.ptr(v), 2 * depth.cols);
    return f;
  }();
  return f;
}

/// The Kinect frame with 20% of the pixels turned into holes and 5% into speckle, both at random.
const Frame& holesFrame() {
  static Frame f = [] {
    Frame f = kinectFrame();
    f.image = boost::make_shared<sensor_msgs::Image>(*f.image);
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> U(0, 1);
    std::uniform_int_distribution<int> speckle(500, 6000);
    uint16_t* px = millimetres(f);
    for (size_t i = 0; i < f.image->data.size() / 2; ++i) {
      const double r = U(rng);
      if (r < 0.20)
        px[i] = 0;
      else if (r < 0.25)
        px[i] = static_cast<uint16_t>(speckle(rng));
    }
    return f;
  }();
  return f;
}

/// The holes frame as 32FC1 metres, NaN where there is no return (as openni2_camera and depth_image_proc
/// publish float depth).
const Frame& holesFrame32F() {
  static Frame f = [] {
    const Frame& mm = holesFrame();
    Frame f = mm;
    f.image = boost::make_shared<sensor_msgs::Image>();
    setImage(f, "32FC1", 4);
    const auto* in = reinterpret_cast<const uint16_t*>(mm.image->data.data());
    auto* out = reinterpret_cast<float*>(f.image->data.data());
    for (size_t i = 0; i < mm.image->data.size() / 2; ++i)
      out[i] = in[i] == 0 ? std::numeric_limits<float>::quiet_NaN() : in[i] * 0.001f;
    return f;
  }();
  return f;
}

/// Real frame 0 of tum_fr1_xyz in 16UC1 millimetres, with the shipped settings or over a wide range.
Frame realFrame(bool wide) {
  const bench::RealFrame& real = bench::realFrame(0);
  Frame f;
  f.camera = real.camera;
  f.world_T_optical = real.world_T_optical;
  f.params = bench::realBand(wide);
  setImage(f, "16UC1", 2);
  std::memcpy(millimetres(f), real.millimetres.data(), f.image->data.size());
  return f;
}
const Frame& realFrameShipped() {
  static const Frame f = realFrame(false);
  return f;
}
const Frame& realFrameWide() {
  static const Frame f = realFrame(true);
  return f;
}

DepthView view(const sensor_msgs::Image& img) {
  DepthView v;
  v.encoding = img.encoding == "32FC1" ? DepthView::Encoding::kMetres32F : DepthView::Encoding::kMillimetres16U;
  v.width = img.width;
  v.height = img.height;
  v.step = img.step;
  v.data = img.data.data();
  return v;
}

void setCounters(benchmark::State& state, const Frame& f, size_t points) {
  const double pixels = static_cast<double>(f.image->width) * f.image->height;
  state.counters["points"] = static_cast<double>(points);
  state.counters["per_pixel"] =
      benchmark::Counter(pixels, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void ours(benchmark::State& state, const Frame& f, bool sse2_only = false) {
  DepthProjector projector(f.camera, f.params);
  if (sse2_only) projector.useSse2Only();
  ProjectionResult r;  // reused across frames, as the DepthToPoints nodelet does
  size_t points = 0;
  for (auto _ : state) {
    projector.project(view(*f.image), f.world_T_optical, r);
    points = r.points.size();
    benchmark::DoNotOptimize(r.points.data());
  }
  setCounters(state, f, points);
}

void depthImageProcPcl(benchmark::State& state, const Frame& f) {
  image_geometry::PinholeCameraModel model;
  model.fromCameraInfo(f.info);
  const DepthProjectionParams& params = f.params;
  const Eigen::Affine3f world_T_optical(f.world_T_optical.matrix().cast<float>());
  const bool metres = f.image->encoding == "32FC1";
  size_t points = 0;
  for (auto _ : state) {
    // As depth_image_proc's PointCloudXyz nodelet does per frame.
    auto cloud_msg = boost::make_shared<sensor_msgs::PointCloud2>();
    cloud_msg->height = f.image->height;
    cloud_msg->width = f.image->width;
    cloud_msg->is_dense = false;
    cloud_msg->is_bigendian = false;
    sensor_msgs::PointCloud2Modifier modifier(*cloud_msg);
    modifier.setPointCloud2FieldsByString(1, "xyz");
    if (metres) {
      depth_image_proc::convert<float>(f.image, cloud_msg, model);
    } else {
      depth_image_proc::convert<uint16_t>(f.image, cloud_msg, model);
    }
    // The user's node: into PCL, into the world frame, keep the height band.
    pcl::PointCloud<pcl::PointXYZ> cloud, world, band;
    pcl::fromROSMsg(*cloud_msg, cloud);
    pcl::transformPointCloud(cloud, world, world_T_optical);
    pcl::PassThrough<pcl::PointXYZ> pass;
    pass.setInputCloud(world.makeShared());
    pass.setFilterFieldName("z");
    pass.setFilterLimits(static_cast<float>(params.h_min), static_cast<float>(params.h_max));
    pass.filter(band);
    points = band.size();
    benchmark::DoNotOptimize(band.points.data());
  }
  setCounters(state, f, points);
}

/// Reads every pixel of the 16-bit frame once and sums them: what the frame costs to read.
void sumUint16(benchmark::State& state, const Frame& f) {
  const auto* px = reinterpret_cast<const uint16_t*>(f.image->data.data());
  const size_t width = f.image->width, height = f.image->height;
  for (auto _ : state) {
    uint64_t sum = 0;
    for (size_t v = 0; v < height; ++v) {
      uint32_t row = 0;  // 640 x 65535 fits: the inner loop stays 32-bit and vectorises
      for (size_t u = 0; u < width; ++u) row += px[v * width + u];
      sum += row;
    }
    benchmark::DoNotOptimize(sum);
  }
  setCounters(state, f, 0);
}

void registerCase(const std::string& name, const Frame& (*frame)()) {
  benchmark::RegisterBenchmark((name + "__ours").c_str(), [frame](benchmark::State& s) {
    ours(s, frame());
  })->Unit(benchmark::kMillisecond);
  // The baseline build of the same loop, which a CPU without AVX2 runs.
  benchmark::RegisterBenchmark((name + "__ours_sse2").c_str(), [frame](benchmark::State& s) {
    ours(s, frame(), true);
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark((name + "__depth_image_proc_pcl").c_str(), [frame](benchmark::State& s) {
    depthImageProcPcl(s, frame());
  })->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  registerCase("Project640x480", syntheticFrame);
  registerCase("Project640x480Kinect", kinectFrame);
  registerCase("Project640x480Holes", holesFrame);
  registerCase("Project640x480Holes32F", holesFrame32F);
  registerCase("Project640x480Real", realFrameShipped);
  registerCase("Project640x480RealWide", realFrameWide);
  benchmark::RegisterBenchmark("ReadFrame640x480__sum_uint16", [](benchmark::State& s) {
    sumUint16(s, kinectFrame());
  })->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

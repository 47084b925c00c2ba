// One 640x480 Kinect frame, depth -> 2D obstacle points in the world frame, against the chain a ROS user
// composes today: depth_image_proc's point_cloud_xyz conversion, pcl::transformPointCloud into the world
// frame, then pcl::PassThrough on z for the height band.
#include <benchmark/benchmark.h>
#include <depth_image_proc/depth_conversions.h>
#include <image_geometry/pinhole_camera_model.h>
#include <pcl/common/transforms.h>
#include <pcl/filters/passthrough.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"

using namespace depth_polygon_nav;

namespace {

struct Frame {
  CameraModel camera = CameraModel::kinect();
  Eigen::Isometry3d world_T_optical;
  sensor_msgs::ImagePtr image = boost::make_shared<sensor_msgs::Image>();
  sensor_msgs::CameraInfo info;
};

/// The thesis head looking 20 degrees (reported) down into a room: floor, a wall 3 m ahead, a box and a
/// table top, ray-cast with the Kinect's millimetre output.
const Frame& frame() {
  static Frame f = [] {
    Frame f;
    const RobotGeometry head;
    f.world_T_optical = head.opticalInFootprint(0.0, 20 * M_PI / 180);
    const CameraModel& c = f.camera;
    f.image->width = c.width;
    f.image->height = c.height;
    f.image->encoding = "16UC1";
    f.image->step = 2 * c.width;
    f.image->data.resize(f.image->step * c.height);
    auto* px = reinterpret_cast<uint16_t*>(f.image->data.data());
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
    f.info.width = c.width;
    f.info.height = c.height;
    f.info.distortion_model = "plumb_bob";
    f.info.D.assign(5, 0.0);
    f.info.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
    f.info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    f.info.P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
    return f;
  }();
  return f;
}

DepthView view(const sensor_msgs::Image& img) {
  DepthView v;
  v.width = img.width;
  v.height = img.height;
  v.step = img.step;
  v.data = img.data.data();
  return v;
}

void Project640x480__ours(benchmark::State& state) {
  const Frame& f = frame();
  const DepthProjector projector(f.camera);
  ProjectionResult r;  // reused across frames, as the DepthToPoints nodelet does
  size_t points = 0;
  for (auto _ : state) {
    projector.project(view(*f.image), f.world_T_optical, r);
    points = r.points.size();
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(Project640x480__ours)->Unit(benchmark::kMillisecond);

void Project640x480__depth_image_proc_pcl(benchmark::State& state) {
  const Frame& f = frame();
  image_geometry::PinholeCameraModel model;
  model.fromCameraInfo(f.info);
  const DepthProjectionParams params;
  const Eigen::Affine3f world_T_optical(f.world_T_optical.matrix().cast<float>());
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
    depth_image_proc::convert<uint16_t>(f.image, cloud_msg, model);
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
  state.counters["points"] = static_cast<double>(points);
}
BENCHMARK(Project640x480__depth_image_proc_pcl)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

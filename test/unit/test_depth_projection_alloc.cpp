// Depth projection into a reused result allocates nothing once it has seen one frame: the global operator new
// of this test binary counts its calls, and the point buffer (Eigen's aligned allocator, malloc underneath)
// must keep its address and capacity.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "depth_polygon_nav/common/pose.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/io/camera_io.hpp"

namespace {
std::atomic<size_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace depth_polygon_nav;

namespace {

struct Frames {
  CameraModel camera;
  Eigen::Isometry3d pose;
  cv::Mat kinect, holes, metres;
};

Frames frames() {
  Frames f;
  f.camera = io::readCameraInfoYaml("data/kinect_frame/camera_info.yaml");
  f.kinect = io::readDepthImage("data/kinect_frame/depth.png");
  f.pose = poseFromXyzRpy(0.2, 0.0, 1.4, 0.0, 0.5, 0.3) * RobotGeometry::cameraLinkToOptical();
  f.holes = f.kinect.clone();
  std::mt19937 rng(4);
  for (auto it = f.holes.begin<uint16_t>(); it != f.holes.end<uint16_t>(); ++it)
    if (rng() % 5 == 0) *it = 0;
  f.holes.convertTo(f.metres, CV_32FC1, 0.001);
  return f;
}

/// Projects the first image to warm `out` up, then every image again, counting allocations after the first.
size_t allocationsAfterTheFirstFrame(const DepthProjector& projector, const Frames& f) {
  ProjectionResult out;
  projector.project(io::depthView(f.kinect), f.pose, out);
  const Point2* storage = out.points.data();
  const size_t capacity = out.points.capacity();
  const size_t before = g_allocations.load();
  for (const cv::Mat* image : {&f.holes, &f.metres, &f.kinect, &f.holes}) {
    projector.project(io::depthView(*image), f.pose, out);
    EXPECT_GT(out.points.size(), 1000u);
    EXPECT_FALSE(out.footprint.empty());
    EXPECT_EQ(out.points.data(), storage);
    EXPECT_EQ(out.points.capacity(), capacity);
  }
  return g_allocations.load() - before;
}

}  // namespace

TEST(DepthProjectionAllocation, NoneOnceTheResultHasSeenAFrame) {
  const Frames f = frames();
  const DepthProjector projector(f.camera);
  EXPECT_EQ(allocationsAfterTheFirstFrame(projector, f), 0u);
  DepthProjector sse2 = projector;
  sse2.useSse2Only();
  EXPECT_EQ(allocationsAfterTheFirstFrame(sse2, f), 0u);
}

TEST(DepthProjectionAllocation, NoneForADistortedCameraEither) {
  Frames f = frames();
  f.camera.D = {-0.25, 0.08, 0.001, -0.0015, -0.01};
  const DepthProjector projector(f.camera);
  EXPECT_EQ(allocationsAfterTheFirstFrame(projector, f), 0u);
}

TEST(DepthProjectionAllocation, TheCounterSeesAllocations) {
  // The check above could pass by counting nothing: a fresh result must count its allocations.
  const Frames f = frames();
  const DepthProjector projector(f.camera);
  const size_t before = g_allocations.load();
  const ProjectionResult fresh = projector.project(io::depthView(f.kinect), f.pose);
  EXPECT_FALSE(fresh.footprint.empty());
  EXPECT_GT(g_allocations.load(), before);
}

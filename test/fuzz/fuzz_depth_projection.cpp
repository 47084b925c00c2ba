// Fuzz target: depth projection. A camera model (size, K, distortion), projection parameters, a world pose and
// an image of random bytes, in either encoding and sometimes with a size or step that does not fit the camera.
// Promise checked: every projected point is finite and the counts are consistent.
#include <Eigen/Geometry>
#include <vector>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::FuzzInput in(data, size);
  CameraModel camera;
  camera.width = in.range(-1, 24);
  camera.height = in.range(-1, 24);
  camera.fx = in.nasty(-50, 200);
  camera.fy = in.nasty(-50, 200);
  camera.cx = in.nasty(-10, 30);
  camera.cy = in.nasty(-10, 30);
  static const char* kModels[] = {"plumb_bob", "rational_polynomial", "", "equidistant"};
  camera.distortion_model = kModels[in.byte() % 4];
  camera.D.resize(in.range(0, 9));
  for (double& d : camera.D) d = in.flag() ? 0.0 : in.nasty(-1, 1);

  DepthProjectionParams params;
  params.min_range = in.nasty(0, 2);
  params.max_range = in.nasty(0, 10);
  params.h_min = in.nasty(-1, 1);
  params.h_max = in.nasty(-1, 3);
  params.footprint_columns = in.range(-1, 80);
  params.footprint_margin = in.nasty(0, 0.5);

  Eigen::Quaterniond q(in.real(-1, 1), in.real(-1, 1), in.real(-1, 1), in.real(-1, 1));
  if (q.norm() < 1e-6) q = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(in.nasty(-5, 5), in.nasty(-5, 5), in.nasty(-1, 2));

  DepthView view;
  view.encoding = in.flag() ? DepthView::Encoding::kMetres32F : DepthView::Encoding::kMillimetres16U;
  const size_t bpp = view.encoding == DepthView::Encoding::kMetres32F ? 4 : 2;
  view.width = camera.width + (in.byte() % 8 == 0 ? 1 : 0);
  view.height = camera.height;
  view.step = static_cast<size_t>(std::max(view.width, 0)) * bpp + in.range(0, 3) * bpp;
  std::vector<uint8_t> pixels(view.step * static_cast<size_t>(std::max(view.height, 0)), 0);
  const size_t copy = std::min(pixels.size(), in.remaining());
  if (copy > 0) std::memcpy(pixels.data(), in.restData(), copy);
  view.data = pixels.data();

  fuzz::allowRefusal([&] {
    const DepthProjector projector(camera, params);
    const ProjectionResult result = projector.project(view, pose);
    if (result.counts.in_band > result.counts.valid || result.counts.valid > result.counts.pixels)
      fuzz::fuzzFail("projection counts out of order");
    if (result.points.size() != result.counts.in_band) fuzz::fuzzFail("one point per in-band pixel");
    for (const Point2& p : result.points)
      if (!isFinite(p)) fuzz::fuzzFail("non-finite projected point");
    const ViewFootprint& fp = result.footprint;
    if (fp.near.size() != fp.bearings.size() || fp.far.size() != fp.bearings.size())
      fuzz::fuzzFail("footprint arrays of different sizes");
  });
  return 0;
}

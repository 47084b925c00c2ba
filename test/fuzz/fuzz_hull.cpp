// Fuzz target: every hull strategy (convex, concave, alpha shape), constructed directly, over fuzzed point sets.
// Promise checked: the hull's vertices are finite input points, at most as many as the distinct finite inputs.
#include <algorithm>
#include <memory>
#include <string>

#include "depth_polygon_nav/hull/alpha_shape.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::FuzzInput in(data, size);
  std::unique_ptr<HullStrategy> strategy;
  MapParameterSource params;
  switch (in.byte() % 3) {
    case 0:
      strategy = std::make_unique<ConvexHull>();
      break;
    case 1:
      strategy = std::make_unique<ConcaveHull>();
      params.set("max_edge", std::to_string(in.nasty(0, 2)));
      break;
    default:
      strategy = std::make_unique<AlphaShape>();
      params.set("alpha_radius", std::to_string(in.flag() ? 0.0 : in.nasty(0, 2)));
      break;
  }
  const Points2 points = fuzz::fuzzPoints(in, 160);
  fuzz::allowRefusal([&] {
    strategy->initialize("fuzz", params);
    const Polygon hull = strategy->hull(points);
    const Points2 distinct = distinctFinitePoints(points);
    if (hull.vertices.size() > distinct.size()) fuzz::fuzzFail("more hull vertices than distinct points");
    for (const Point2& v : hull.vertices) {
      if (std::find(distinct.begin(), distinct.end(), v) == distinct.end())
        fuzz::fuzzFail("hull vertex that is not an input point");
    }
  });
  return 0;
}

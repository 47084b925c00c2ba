// The grid-indexed geometry against its brute-force definitions, on random and adversarial input (lattice
// points on cell borders, collinear and overlapping edges, duplicates, long edges):
//   IndexedRing::crosses     == segmentCrossesRing (every edge tested), also through insertions and removals
//   isSimplePolygon          == the all-pairs test
//   concaveHull, smoothing   == straightforward versions scanning every point / edge per step, bit for bit
//   convexHullWithBoundaryPoints == the scan of every point per hull edge
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "depth_polygon_nav/polygon/indexed_ring.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"
#include "depth_polygon_nav/polygon/smoothing.hpp"

using namespace depth_polygon_nav;

namespace reference {

bool isSimple(const Points2& ring) {
  const size_t n = ring.size();
  if (n < 3 || signedArea2(ring) == 0.0) return false;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (ring[i] == ring[j]) return false;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const Point2 &a = ring[i], &b = ring[(i + 1) % n], &c = ring[j], &d = ring[(j + 1) % n];
      if (j == i + 1 || (i == 0 && j == n - 1)) {
        const Point2& shared = (j == i + 1) ? b : a;
        const Point2& p = (j == i + 1) ? a : b;
        const Point2& q = (j == i + 1) ? d : c;
        if (cross(shared, p, q) == 0.0 && (p - shared).dot(q - shared) > 0.0) return false;
      } else if (segmentsIntersect(a, b, c, d)) {
        return false;
      }
    }
  }
  return true;
}

// Every point tested against every convex hull edge.
Points2 convexWithBoundary(const Points2& points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const Points2 hull = convexHull(points);
  if (hull.size() < 3) return hull;
  Points2 ring;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Point2 &a = hull[i], &b = hull[(i + 1) % hull.size()];
    std::vector<std::pair<double, Point2>> on_edge;
    for (const auto& p : points)
      if (isFinite(p) &&
          CGAL::collinear(K::Point_2(a.x(), a.y()), K::Point_2(p.x(), p.y()), K::Point_2(b.x(), b.y())) &&
          CGAL::collinear_are_strictly_ordered_along_line(K::Point_2(a.x(), a.y()), K::Point_2(p.x(), p.y()),
                                                          K::Point_2(b.x(), b.y())))
        on_edge.emplace_back((p - a).squaredNorm(), p);
    std::sort(on_edge.begin(), on_edge.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
    ring.push_back(a);
    for (const auto& e : on_edge)
      if (e.second != ring.back()) ring.push_back(e.second);
  }
  return ring;
}

// hullfit as concave_hull.hpp states it, every point scanned for each edge, every edge for each guard.
Points2 concaveHull(const Points2& input, double max_edge) {
  const Points2 points = distinctFinitePoints(input);
  Points2 ring = convexWithBoundary(points);
  if (ring.size() < 3) return ring;
  std::reverse(ring.begin(), ring.end());
  std::vector<bool> on_hull(points.size(), false);
  for (const auto& v : ring)
    for (size_t k = 0; k < points.size(); ++k) on_hull[k] = on_hull[k] || points[k] == v;
  for (size_t i = 0; i < ring.size();) {
    const size_t j = (i + 1) % ring.size();
    const Point2 a = ring[i], b = ring[j], ab = b - a;
    const double len2 = ab.squaredNorm();
    size_t best = points.size();
    double best_angle = HUGE_VAL, best_d2 = 0.0;
    for (size_t k = 0; k < points.size() && len2 > max_edge * max_edge; ++k) {
      const Point2 ac = points[k] - a;
      const double d2 = ac.squaredNorm(), cw = ab.y() * ac.x() - ab.x() * ac.y();
      if (on_hull[k] || d2 >= len2 || cw < 0.0) continue;
      const double angle = 1.0 - ab.dot(ac) / std::sqrt(len2 * d2);
      if (angle < best_angle || (angle == best_angle && d2 < best_d2)) {
        best = k;
        best_angle = angle;
        best_d2 = d2;
      }
    }
    if (best == points.size() || segmentCrossesRing(ring, a, points[best], i, i) ||
        segmentCrossesRing(ring, points[best], b, j, j)) {
      ++i;
      continue;
    }
    ring.insert(ring.begin() + static_cast<long>(i) + 1, points[best]);
    on_hull[best] = true;
  }
  std::reverse(ring.begin(), ring.end());
  return ring;
}

template <class Drop>
void dropVertices(Points2& ring, Drop drop) {
  double area2 = signedArea2(ring);
  bool changed = true;
  while (changed && ring.size() > 3) {
    changed = false;
    for (size_t i = 0; i < ring.size() && ring.size() > 3;) {
      const size_t n = ring.size(), prev = (i + n - 1) % n, next = (i + 1) % n;
      const double after = area2 - cross(ring[prev], ring[i], ring[next]);
      if (drop(ring[prev], ring[i], ring[next]) && after != 0.0 && (after > 0) == (area2 > 0) &&
          !chordCrossesRing(ring, prev, next)) {
        ring.erase(ring.begin() + static_cast<long>(i));
        area2 = after;
        changed = true;
        continue;
      }
      ++i;
    }
  }
}

// The two vertex-dropping passes of smoothing.hpp (without Douglas-Peucker), on a vector.
Points2 smooth(const Points2& vertices, const SmoothingParams& params) {
  Points2 ring = vertices;
  if (ring.size() < 4) return ring;
  const double d2 = params.min_vertex_distance * params.min_vertex_distance, tol = params.collinear_tolerance;
  if (d2 > 0.0)
    dropVertices(ring, [&](const Point2& p, const Point2& v, const Point2&) { return (v - p).squaredNorm() < d2; });
  if (tol > 0.0)
    dropVertices(
        ring, [&](const Point2& p, const Point2& v, const Point2& n) { return pointSegmentDistance(v, p, n) < tol; });
  return ring;
}

}  // namespace reference

namespace {

// A star-shaped ring of random radii, simple unless `lattice` > 0 snaps it to a grid of that step (then
// edges may overlap, touch or fold, and many vertices lie on cell borders).
Points2 randomStar(std::mt19937& rng, int n, double lattice, const Point2& offset = Point2(0, 0)) {
  std::uniform_real_distribution<double> r(0.2, 1.0), jitter(-0.4, 0.4);
  Points2 ring;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * (k + 0.5 + jitter(rng)) / n;
    Point2 p = 3.0 * r(rng) * Point2(std::cos(a), std::sin(a));
    if (lattice > 0.0) p = (p / lattice).array().round().matrix() * lattice;
    ring.push_back(p + offset);
  }
  return ring;
}

// Noisy points of a Kinect-like wall cluster: an L of walls 6 m and 3 m long seen from (3, 2), each point
// displaced along its ray by Gaussian noise growing with the square of range (about 2.5 cm at 4 m), rounded
// to 5 mm as quantised depths give (so there are duplicates), plus a dense patch near the robot.
Points2 kinectWall(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> unit(0.0, 1.0);
  const Point2 robot(3.0, 2.0);
  Points2 pts;
  for (int k = 0; k < n; ++k) {
    const double s = 9.0 * u(rng);
    Point2 p = s < 6.0 ? Point2(s, 0.0) : Point2(6.0, s - 6.0);
    if (k % 10 == 0) p = Point2(2.5 + 0.4 * u(rng), 1.0 + 0.02 * u(rng));  // a chair leg's face up close
    const Point2 ray = p - robot;
    const double range = ray.norm();
    p += ray / range * (0.0015 * range * range * unit(rng));
    pts.push_back((p / 0.005).array().round().matrix() * 0.005);
  }
  return pts;
}

// Clusters as the hull tests use them: noisy L / arc / rectangle outlines, and lattice points.
Points2 randomCluster(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.005 + 0.02 * u(rng));
  const int n = 30 + static_cast<int>(u(rng) * 700);
  Points2 pts;
  for (int k = 0; k < n; ++k) {
    const double t = u(rng), s = 3.0 * t;
    Point2 p;
    switch (kind % 4) {
      case 0:
        p = s < 1 ? Point2(0, s) : (s < 2 ? Point2(s - 1, 0) : Point2(1, s - 2));
        break;
      case 1:
        p = Point2(std::cos(t * 5.0), std::sin(t * 5.0));
        break;
      case 2:  // rectangle outline with few distinct x and y: collinear runs, points on hull edges
        p = Point2(std::round(20 * u(rng)) * 0.05, std::round(4 * t) * 0.25);
        pts.push_back(p);
        continue;
      default:  // lattice blob with duplicates
        pts.push_back(Point2(std::round(30 * u(rng) * u(rng)), std::round(30 * u(rng))) * 0.02);
        continue;
    }
    pts.push_back(p + Point2(noise(rng), noise(rng)));
  }
  return pts;
}

// The query segments a guard sees, and harder ones: chords between ring vertices, a vertex to a random
// point, along an edge and beyond it, degenerate, and lattice segments.
std::pair<Point2, Point2> randomQuery(std::mt19937& rng, const Points2& ring, double lattice,
                                      const Point2& offset = Point2(0, 0)) {
  std::uniform_int_distribution<size_t> pick(0, ring.size() - 1);
  std::uniform_real_distribution<double> u(-3.5, 3.5);
  auto point = [&] {
    const Point2 p(u(rng), u(rng));
    return Point2(offset + (lattice > 0.0 ? Point2((p / lattice).array().round().matrix() * lattice) : p));
  };
  Point2 a = ring[pick(rng)], b = a;
  switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
    case 0:
      b = ring[pick(rng)];
      break;
    case 1:
      b = point();
      break;
    case 2: {
      const size_t i = pick(rng);
      const Point2 e = ring[(i + 1) % ring.size()] - ring[i];
      a = ring[i] + 0.5 * e;
      b = ring[i] + 2.0 * e;
      break;
    }
    case 3:  // a point
      break;
    default:
      a = point();
      b = point();
  }
  return {a, b};
}

size_t indexIn(const std::vector<uint32_t>& order, uint32_t id) {
  return static_cast<size_t>(std::find(order.begin(), order.end(), id) - order.begin());
}

// Random queries of `index` against segmentCrossesRing on `mirror`, the same ring as a vector (vertex id
// order[k] at mirror[k]); answers counted in answers[false / true].
void expectSameAnswers(std::mt19937& rng, IndexedRing& index, const Points2& mirror, const std::vector<uint32_t>& order,
                       double lattice, const Point2& offset, int queries, size_t answers[2]) {
  for (int q = 0; q < queries; ++q) {
    const auto [p, r] = randomQuery(rng, mirror, lattice, offset);
    const uint32_t s1 = order[rng() % order.size()], s2 = order[rng() % order.size()];
    const bool expected = segmentCrossesRing(mirror, p, r, indexIn(order, s1), indexIn(order, s2));
    ASSERT_EQ(index.crosses(p, r, s1, s2), expected) << "query " << q << ": " << p.transpose() << " " << r.transpose();
    ++answers[expected];
  }
}

}  // namespace

TEST(IndexedRing, CrossesDecidesAsTheScanOfEveryEdge) {
  std::mt19937 rng(11);
  size_t answers[2] = {0, 0};
  for (int trial = 0; trial < 300; ++trial) {
    const double lattice = trial % 3 == 0 ? 0.25 : 0.0;
    const Point2 offset = trial % 5 == 0 ? Point2(1e5, -2e4) : Point2(0, 0);
    const Points2 ring = randomStar(rng, 3 + static_cast<int>(rng() % 150), lattice, offset);
    std::vector<uint32_t> ids(ring.size());
    std::iota(ids.begin(), ids.end(), 0u);
    // The ring's own layout, or one whose cell borders fall on the lattice.
    const GridLayout layout =
        trial % 2 ? ringLayout(ring)
                  : GridLayout(offset - Point2(3, 3), offset + Point2(3, 3), lattice > 0.0 ? lattice : 0.1, 100000);
    IndexedRing index;
    index.reset(ring, ids, layout);
    SCOPED_TRACE(trial);
    expectSameAnswers(rng, index, ring, ids, lattice, offset, 200, answers);
  }
  EXPECT_GT(answers[true], 5000u);
  EXPECT_GT(answers[false], 5000u);
}

TEST(IndexedRing, StaysInStepThroughInsertionsAndRemovals) {
  std::mt19937 rng(12);
  size_t answers[2] = {0, 0};
  for (int trial = 0; trial < 40; ++trial) {
    const double lattice = trial % 2 ? 0.1 : 0.0;
    // Spare points to insert; a small cell makes most edges long, so the list of long edges overflows.
    Points2 points = randomStar(rng, 120, lattice);
    const size_t on_ring = trial % 4 == 0 ? 100 : 12;
    std::vector<uint32_t> order(on_ring);
    std::iota(order.begin(), order.end(), 0u);
    const double cell = trial % 3 == 0 ? 0.01 : 0.3;
    IndexedRing index;
    index.reset(points, order, GridLayout(Point2(-3, -3), Point2(3, 3), cell, 1000000));
    std::vector<uint32_t> spare(points.size() - on_ring);
    std::iota(spare.begin(), spare.end(), static_cast<uint32_t>(on_ring));
    for (int edit = 0; edit < 150; ++edit) {
      if ((rng() % 2 == 0 || spare.empty()) && order.size() > 3) {
        const size_t i = rng() % order.size();
        index.erase(order[i]);
        spare.push_back(order[i]);
        order.erase(order.begin() + static_cast<long>(i));
      } else if (!spare.empty()) {
        const size_t i = rng() % order.size(), s = rng() % spare.size();
        index.insertAfter(order[i], spare[s]);
        order.insert(order.begin() + static_cast<long>(i) + 1, spare[s]);
        spare.erase(spare.begin() + static_cast<long>(s));
      }
      ASSERT_EQ(index.size(), order.size());
      Points2 mirror;
      for (uint32_t v : order) mirror.push_back(points[v]);
      for (size_t k = 0; k < order.size(); ++k) {
        ASSERT_EQ(index.next(order[k]), order[(k + 1) % order.size()]);
        ASSERT_EQ(index.prev(order[(k + 1) % order.size()]), order[k]);
      }
      SCOPED_TRACE(testing::Message() << "trial " << trial << " edit " << edit);
      expectSameAnswers(rng, index, mirror, order, lattice, Point2(0, 0), 20, answers);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(answers[true], 10000u);
  EXPECT_GT(answers[false], 10000u);
}

TEST(IndexedRing, RingOfLongSpikesKeepsItsAnswers) {
  // 2000 spikes across a 100 x 100 grid: far more cell entries than the index keeps, so most edges go to the
  // list every query tests. The answers must not change, through edits either.
  std::mt19937 rng(18);
  Points2 points;
  for (int k = 0; k < 2000; ++k) {
    const double a = 2.0 * M_PI * k / 2000, r = k % 2 ? 2.9 : 0.05;
    points.push_back(r * Point2(std::cos(a), std::sin(a)));
  }
  std::vector<uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  IndexedRing index;
  index.reset(points, order, GridLayout(Point2(-3, -3), Point2(3, 3), 0.06, 100000));
  EXPECT_GT(index.listedEdges(), 200u);
  size_t answers[2] = {0, 0};
  for (int edit = 0; edit < 40; ++edit) {
    const size_t i = rng() % order.size();
    index.erase(order[i]);
    order.erase(order.begin() + static_cast<long>(i));
    Points2 mirror;
    for (uint32_t v : order) mirror.push_back(points[v]);
    expectSameAnswers(rng, index, mirror, order, 0.0, Point2(0, 0), 50, answers);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(answers[true], 500u);
  EXPECT_GT(answers[false], 20u);
}

TEST(IsSimplePolygon, DecidesAsTheTestOfAllPairs) {
  std::mt19937 rng(13);
  size_t simple = 0, not_simple = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 3 + static_cast<int>(rng() % 60);
    Points2 ring;
    switch (trial % 4) {
      case 0:  // star: simple
        ring = randomStar(rng, n, 0.0);
        break;
      case 1:  // snapped star: touching, overlapping, folded edges, repeated vertices
        ring = randomStar(rng, n, 0.5);
        break;
      case 2: {  // random polygon on a small lattice
        std::uniform_int_distribution<int> c(0, 4);
        for (int k = 0; k < std::min(n, 8); ++k) ring.emplace_back(c(rng), c(rng));
        break;
      }
      default: {  // star with one vertex moved onto another vertex or edge
        ring = randomStar(rng, std::max(n, 5), 0.0);
        const size_t i = rng() % ring.size(), j = rng() % ring.size();
        ring[i] = rng() % 2 ? ring[j] : 0.5 * (ring[j] + ring[(j + 1) % ring.size()]);
      }
    }
    const bool expected = reference::isSimple(ring);
    ASSERT_EQ(isSimplePolygon(ring), expected) << "trial " << trial;
    (expected ? simple : not_simple) += 1;
  }
  EXPECT_GT(simple, 800u);
  EXPECT_GT(not_simple, 800u);
}

TEST(ConvexHullWithBoundaryPoints, SameAsTheScanOfEveryPointPerEdge) {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 200; ++trial) {
    const Points2 pts = randomCluster(rng, trial);
    ASSERT_EQ(convexHullWithBoundaryPoints(pts), reference::convexWithBoundary(distinctFinitePoints(pts)))
        << "trial " << trial;
  }
}

TEST(ConcaveHull, SameAsTheScanOfEveryPointPerStep) {
  std::mt19937 rng(15);
  size_t carved = 0;
  for (int trial = 0; trial < 240; ++trial) {
    Points2 pts = randomCluster(rng, trial);
    if (trial % 7 == 0) pts.push_back(Point2(NAN, 1.0));
    if (trial % 5 == 0)  // far from the origin: coordinates with fewer digits to spare
      for (auto& p : pts) p += Point2(1e4, -3e3);
    if (trial % 11 == 0)  // and a second group far away: very long edges over a fine grid
      for (size_t k = 0, n = pts.size(); k < n; k += 3) pts.push_back(pts[k] + Point2(300.0, 40.0));
    const double max_edge = std::array<double, 4>{0.02, 0.05, 0.1, 0.3}[trial % 4];
    const Points2 hull = concaveHull(pts, max_edge);
    ASSERT_EQ(hull, reference::concaveHull(pts, max_edge)) << "trial " << trial << " max_edge " << max_edge;
    carved += hull.size() > convexHullWithBoundaryPoints(pts).size() ? 1 : 0;
  }
  EXPECT_GT(carved, 150u);  // most inputs are carved, so the comparison covers the search and the guard
}

TEST(Smoothing, SameAsErasingFromAVectorWithTheFullGuard) {
  std::mt19937 rng(16);
  size_t reduced = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Points2 ring;
    if (trial % 3 == 0) {
      ring = randomStar(rng, 4 + static_cast<int>(rng() % 300), trial % 2 ? 0.02 : 0.0);
    } else {
      ring = concaveHull(randomCluster(rng, trial), 0.05);
    }
    SmoothingParams params;
    params.min_vertex_distance = std::array<double, 3>{0.0, 0.01, 0.05}[trial % 3];
    params.collinear_tolerance = std::array<double, 4>{0.005, 0.0, 0.02, 0.1}[trial % 4];
    const Points2 out = smoothPolygon(ring, params);
    ASSERT_EQ(out, reference::smooth(ring, params)) << "trial " << trial;
    reduced += out.size() < ring.size() ? 1 : 0;
  }
  EXPECT_GT(reduced, 200u);
}

TEST(ConcaveHull, LongNoisyKinectOutlineStaysSimpleAndHoldsEveryPoint) {
  std::mt19937 rng(17);
  const Points2 pts = kinectWall(rng, 6000);
  const Points2 distinct = distinctFinitePoints(pts);
  ASSERT_LT(distinct.size(), pts.size());  // the quantisation made duplicates
  const Points2 hull = concaveHull(pts, 0.1);
  EXPECT_EQ(hull, reference::concaveHull(pts, 0.1));
  ASSERT_GT(hull.size(), 300u);  // hundreds of vertices along 9 m of ragged wall
  EXPECT_TRUE(isSimplePolygon(hull));
  EXPECT_TRUE(reference::isSimple(hull));
  EXPECT_GT(signedArea2(hull), 0.0);
  for (const auto& p : distinct) ASSERT_TRUE(containsPoint(hull, p, 1e-9)) << p.transpose();
  // The hull follows the wall: far less area than the convex hull of the L.
  EXPECT_LT(polygonArea(hull), 0.2 * polygonArea(convexHull(pts)));

  const Points2 smooth = smoothPolygon(hull, SmoothingParams{});
  EXPECT_EQ(smooth, reference::smooth(hull, SmoothingParams{}));
  EXPECT_LT(smooth.size(), hull.size());
  EXPECT_TRUE(reference::isSimple(smooth));
  EXPECT_GT(signedArea2(smooth), 0.0);
}

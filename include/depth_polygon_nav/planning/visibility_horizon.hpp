// Which departures from a vertex circle can be collision-free, decided before any is checked, so that a
// circle's departure list holds the tangents to what it may see instead of to every circle of the map.
//
// A departure from the circle (c, rho) on side s runs along the line at signed offset o = -s * rho from c
// (offset of x: (x - c) . left(u) for the direction u), from along-distance 0 (the tangent point) to its
// length. An obstacle point at along-distance in (0, length] whose offset is within r of o lies closer than
// r to the departure, so the departure is blocked (the exact segment test would reject it). For a point at
// distance D from c that holds for one interval of directions, and over an edge for the interval between
// the extremes of its ends (each direction's line meets a segment at most once, so the interval ends move
// monotonically along it). The horizon keeps, for every direction bin that such an interval covers
// completely, the least farthest-distance of the edges covering it: a departure in that bin longer than
// that is blocked. For r = 0 the band is the line itself and only proper crossings of an edge count.
//
// Directions are pseudo-angles (monotone in the angle, computed without trigonometry); intervals are shrunk
// and ranges widened by rounding margins, so a pruned departure is always one the exact test rejects.
// sweep() walks the cells of a grid outwards from c through the cells some departure may still cross.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/planning/uniform_grid.hpp"

namespace depth_polygon_nav {

/// Monotone stand-in for the angle of v (v != 0): [0, 4) counter-clockwise from +x, one unit per quadrant. It
/// never changes faster than the angle itself.
inline double pseudoAngle(const Point2& v) {
  const double x = v.x(), y = v.y();
  if (y >= 0.0) return x >= 0.0 ? y / (x + y) : 1.0 - x / (y - x);
  return x < 0.0 ? 2.0 - y / (-x - y) : 3.0 + x / (x - y);
}

class VisibilityHorizon {
 public:
  static constexpr int kBins = 512;  ///< a power of two
  /// The band is shrunk by this (m): a point inside it is at least this much closer than r to the departure,
  /// far above the exact test's tolerance and the rounding of the offsets.
  static constexpr double kOffsetMargin = 1e-7;
  /// Departures shorter than this (m) are never pruned: their direction is too uncertain at large coordinates.
  static constexpr double kShortest = 0.05;

  /// Starts over for the departures of circle (c, rho) on `side` (+1: the circle on the left) for a robot
  /// of radius r towards circles of radius at most target_rho.
  void reset(const Point2& c, double rho, int side, double r, double target_rho);
  /// Only departures along directions in the counter-clockwise arc from `first` to `last` will be asked
  /// about: every other direction counts as blocked.
  void restrict(const Point2& first, const Point2& last);
  /// False when nothing within the circle (center, radius) can lower the horizon (it lies behind it).
  bool mayLower(const Point2& center, double radius) const;
  /// Adds the edges of an obstacle (forEachEdge of its vertices); `solid`: a counter-clockwise ring with
  /// interior, `convex`: and convex; `near`: a lower bound of its distance from c. Edges too close to c to be
  /// handled exactly are skipped.
  void addObstacle(const Points2& vertices, bool solid, bool convex, double near);
  /// True when a departure along `direction` (any length) that is `length` long is certainly blocked.
  bool blocked(const Point2& direction, double length) const { return length > limit(binOf(pseudoAngle(direction))); }
  /// False when no departure that ends on the circle (center, radius) can be free (a cheap superset test).
  bool mayReachCircle(const Point2& center, double radius) const;
  /// False when no departure that ends within `box` can be free.
  bool mayReach(const Box2& box) const;

  /// Breadth-first over the cells of `grid` from the one holding c: calls visit(cell) for that cell and
  /// every cell a free departure may end in or pass through (a superset), given the blockers added so far.
  /// `visit` may add blockers, which prunes the rest of the walk.
  template <class Visit>
  void sweep(const UniformGrid& grid, Visit&& visit);

 private:
  struct Interval {
    double lo, hi, far, mu;
  };
  bool edgeInterval(int i, int j, double& p, Interval& iv) const;
  void cover(double lo, double hi, double distance);
  static int binOf(double pseudo) { return static_cast<int>(std::floor(pseudo * (kBins / 4.0))) & (kBins - 1); }
  double limit(int bin) const { return std::max(bins_[bin], kShortest) + kOffsetMargin; }
  /// True when some bin overlapping the lifted pseudo-angles [lo, hi] allows departures of `length`.
  bool anyOpen(double lo, double hi, double length) const;

  Point2 c_ = Point2::Zero();
  double o_ = 0.0;                  ///< offset of the departure lines
  double o_lo_ = 0.0, o_hi_ = 0.0;  ///< offsets of the blocking band
  bool band_ = true;                ///< false: the band is the line (r = 0), only crossings count
  double keep_out_ = 0.0;           ///< edges nearer to c than this are skipped
  double target_rho_ = 0.0;
  double scale_ = 1.0;              ///< coordinate magnitude, for rounding margins
  static constexpr int kGroup = 8;  ///< bins per entry of groups_
  std::array<double, kBins> bins_{};
  std::array<double, kBins / kGroup> groups_{};  ///< at least the largest bin of each group
  struct Vertex {
    Point2 d;        ///< vertex - c
    double dist, p;  ///< distance and pseudo-angle from c
    double lo, hi;   ///< lifted pseudo-angles of the band's two offset lines through it, relative to p
    bool usable;     ///< looked at, and farther than keep_out_
    bool front;      ///< touches an edge that faces c (solid rings far from c)
    bool facing;     ///< the edge from this vertex faces c
  };
  std::vector<Vertex> vertices_;
  double turn(const Vertex& v, double o, double inward) const;
  void place(Vertex& v) const;
  // The steps of addObstacle, on vertices_ (their d set).
  void coverSilhouetteChord();  ///< a convex ring far from c: the chord between its extreme directions
  void markFrontEdges();        ///< sets facing and front
  void coverEdgeChains(bool cull);
  /// A run of consecutive usable edges and the union of their intervals.
  struct Chain {
    Interval span{};
    size_t edges = 0;
    void extend(const Interval& iv);
  };
  void flush(Chain& chain);  ///< covers the union of a chain of two or more edges, and empties it
  // sweep() scratch
  std::vector<unsigned> seen_;
  unsigned serial_ = 0;
  std::vector<int> queue_;
};

template <class Visit>
void VisibilityHorizon::sweep(const UniformGrid& grid, Visit&& visit) {
  if (seen_.size() != static_cast<size_t>(grid.cellCount())) seen_.assign(grid.cellCount(), 0u);
  if (++serial_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0u);
    serial_ = 1;
  }
  queue_.clear();
  const int start = grid.index(grid.cellX(c_.x()), grid.cellY(c_.y()));
  queue_.push_back(start);
  seen_[start] = serial_;
  for (size_t head = 0; head < queue_.size(); ++head) {
    const int cell = queue_[head];
    const int i = cell % grid.nx(), j = cell / grid.nx();
    if (cell != start && !mayReach(grid.cellReach(i, j).grown(target_rho_))) continue;
    visit(cell);
    // Side neighbours suffice: a segment through a corner also touches the cells beside it (closed boxes).
    constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& step : kSteps) {
      const int ni = i + step[0], nj = j + step[1];
      if (ni < 0 || nj < 0 || ni >= grid.nx() || nj >= grid.ny()) continue;
      const int n = grid.index(ni, nj);
      if (seen_[n] == serial_) continue;
      seen_[n] = serial_;
      queue_.push_back(n);
    }
  }
}

}  // namespace depth_polygon_nav

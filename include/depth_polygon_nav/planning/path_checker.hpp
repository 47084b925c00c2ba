// Independent check of a planned path: continuity, end points, and the exact clearance of every line and
// arc piece against every polygon edge (brute force, no spatial index), plus an interior test. It shares
// no code with the planners beyond the distance functions, so tests can hold any planner to it.
#pragma once

#include <string>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/planning/path.hpp"

namespace depth_polygon_nav {

struct PathCheckReport {
  bool valid = false;
  double clearance = 0.0;  ///< smallest distance from the path to any polygon (0 when it enters one)
  int piece = -1;          ///< first offending piece, -1 when the problem is not a single piece
  std::string problem;     ///< empty when valid
};

class PathChecker {
 public:
  /// `tolerance` absorbs rounding: a path is accepted with clearance >= radius - tolerance.
  explicit PathChecker(Polygons polygons, double tolerance = 1e-7);

  PathCheckReport check(const Path& path, const Point2& start, const Point2& goal, double radius) const;
  /// Distance from one piece to the obstacles; 0 when any part of it lies inside a polygon.
  double clearance(const PathPiece& piece) const;
  /// Distance from a point to the obstacles; 0 inside a polygon.
  double clearance(const Point2& p) const;
  /// True when part of the piece lies inside a polygon or it crosses a segment obstacle (a contact with
  /// the boundary alone does not count).
  bool entersObstacle(const PathPiece& piece) const;

 private:
  bool segmentEntersPolygon(const Segment& s, const Points2& poly) const;
  bool arcEntersPolygon(const Arc& a, const Points2& poly) const;
  bool strictlyInside(const Point2& p, const Points2& poly) const;

  Polygons polygons_;
  double tol_;
};

}  // namespace depth_polygon_nav

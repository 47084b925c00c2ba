// Paths made of straight segments and circular arcs (thesis eq. 4.6/4.7). Every arc carries its own radius,
// because the safeguard (thesis 4.4.4) grows vertex circles to different radii.
#pragma once

#include <cstddef>
#include <variant>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// Default cap on the points of Path::sample: 1 km at 1 cm, a few MB.
constexpr size_t kMaxPathSamples = 100000;

struct Segment {
  Point2 from = Point2::Zero();
  Point2 to = Point2::Zero();
  double length() const { return (to - from).norm(); }
};

/// An arc of the circle (center, radius) from `from` to `to`, counter-clockwise when `ccw` is true.
/// `from` and `to` lie on the circle; the arc sweeps less than a full turn (from == to is a zero arc).
struct Arc {
  Point2 center = Point2::Zero();
  double radius = 0.0;
  Point2 from = Point2::Zero();
  Point2 to = Point2::Zero();
  bool ccw = true;

  /// Swept angle in [0, 2*pi), measured in the arc's direction.
  double sweep() const;
  double length() const { return radius * sweep(); }
  /// Point at angle `t` (radians, in the arc's direction) after `from`.
  Point2 pointAt(double t) const;
  /// Angle of `from` around the center (atan2).
  double startAngle() const;
};

/// Normalizes an angle to [0, 2*pi).
double wrapTwoPi(double a);

using PathPiece = std::variant<Segment, Arc>;

struct Path {
  std::vector<PathPiece> pieces;

  bool empty() const { return pieces.empty(); }
  double length() const;
  Point2 start() const;
  Point2 end() const;
  /// Points along the path no farther than `spacing` apart (both ends included). An empty path gives none.
  /// Throws InputError, before allocating, when that takes more than max_points points (or the length is
  /// not finite).
  Points2 sample(double spacing, size_t max_points = kMaxPathSamples) const;
  /// Appends a segment, skipping zero-length ones.
  void addSegment(const Point2& a, const Point2& b);
  /// Appends an arc, skipping zero-length ones.
  void addArc(const Arc& arc);
};

double pieceLength(const PathPiece& p);
Point2 pieceStart(const PathPiece& p);
Point2 pieceEnd(const PathPiece& p);

}  // namespace depth_polygon_nav

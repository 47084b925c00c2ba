#include "depth_polygon_nav/planning/path.hpp"
#include "depth_polygon_nav/common/errors.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace depth_polygon_nav {

double wrapTwoPi(double a) {
  const double two_pi = 2.0 * M_PI;
  // Differences of two atan2 angles need at most one turn; fmod only for anything wider.
  if (a < 0.0 && a >= -two_pi) a += two_pi;
  if (a >= two_pi && a < 2.0 * two_pi) a -= two_pi;
  if (a >= 0.0 && a < two_pi) return a;
  a = std::fmod(a, two_pi);
  if (a < 0.0) a += two_pi;
  return a >= two_pi ? 0.0 : a;
}

double Arc::startAngle() const { return std::atan2(from.y() - center.y(), from.x() - center.x()); }

double Arc::sweep() const {
  if (radius <= 0.0) return 0.0;
  const double a0 = startAngle();
  const double a1 = std::atan2(to.y() - center.y(), to.x() - center.x());
  double s = wrapTwoPi(ccw ? a1 - a0 : a0 - a1);
  // from == to up to rounding is a zero arc, not a full turn.
  if (s > 2.0 * M_PI - 1e-12) s = 0.0;
  return s;
}

Point2 Arc::pointAt(double t) const {
  const double a = startAngle() + (ccw ? t : -t);
  return center + radius * Point2(std::cos(a), std::sin(a));
}

double pieceLength(const PathPiece& p) {
  return std::visit([](const auto& x) { return x.length(); }, p);
}
Point2 pieceStart(const PathPiece& p) {
  return std::visit([](const auto& x) { return x.from; }, p);
}
Point2 pieceEnd(const PathPiece& p) {
  return std::visit([](const auto& x) { return x.to; }, p);
}

double Path::length() const {
  double l = 0.0;
  for (const auto& p : pieces) l += pieceLength(p);
  return l;
}

Point2 Path::start() const {
  if (pieces.empty()) throw std::logic_error("Path::start of an empty path");
  return pieceStart(pieces.front());
}

Point2 Path::end() const {
  if (pieces.empty()) throw std::logic_error("Path::end of an empty path");
  return pieceEnd(pieces.back());
}

void Path::addSegment(const Point2& a, const Point2& b) {
  if ((b - a).norm() > 1e-12) pieces.emplace_back(Segment{a, b});
}

void Path::addArc(const Arc& arc) {
  if (arc.length() > 1e-12) pieces.emplace_back(arc);
}

Points2 Path::sample(double spacing, size_t max_points) const {
  if (!(spacing > 0.0)) throw InputError("Path::sample: spacing must be > 0");
  Points2 out;
  if (pieces.empty()) return out;
  // Count first, in double: a length over spacing can exceed any integer type.
  std::vector<size_t> steps(pieces.size());
  double total = 1.0;
  for (size_t k = 0; k < pieces.size(); ++k) {
    const double n = std::max(1.0, std::ceil(pieceLength(pieces[k]) / spacing));
    total += n;
    if (!(total <= static_cast<double>(max_points)))
      throw InputError("Path::sample: a path of " + std::to_string(length()) + " m every " + std::to_string(spacing) +
                       " m needs more than " + std::to_string(max_points) + " points");
    steps[k] = static_cast<size_t>(n);
  }
  out.reserve(static_cast<size_t>(total));
  out.push_back(start());
  for (size_t k = 0; k < pieces.size(); ++k) {
    const auto& piece = pieces[k];
    const size_t n = steps[k];
    for (size_t i = 1; i <= n; ++i) {
      const double f = static_cast<double>(i) / static_cast<double>(n);
      if (const auto* s = std::get_if<Segment>(&piece)) {
        out.push_back(s->from + f * (s->to - s->from));
      } else {
        const auto& a = std::get<Arc>(piece);
        out.push_back(i == n ? a.to : a.pointAt(f * a.sweep()));
      }
    }
  }
  return out;
}

}  // namespace depth_polygon_nav

#include "depth_polygon_nav/sim/rooms_world.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "depth_polygon_nav/planning/obstacle_field.hpp"

namespace depth_polygon_nav {

namespace {

/// Vertices per room of roomsWorldOptionsFor's rooms, measured over many seeds.
constexpr double kVerticesPerRoom = 58.0;

struct Rect {
  Point2 center;
  Point2 half;
  double angle = 0.0;
  Points2 corners() const {
    const Point2 u(std::cos(angle), std::sin(angle)), v(-u.y(), u.x());
    return {center - half.x() * u - half.y() * v, center + half.x() * u - half.y() * v,
            center + half.x() * u + half.y() * v, center - half.x() * u + half.y() * v};
  }
  Box2 box() const {
    Box2 b;
    for (const Point2& p : corners()) b.extend(p);
    return b;
  }
};

bool overlaps(const Box2& a, const Box2& b) { return boxGap(a, b) <= 0.0; }

bool inside(const Box2& inner, const Box2& outer) { return outer.contains(inner.min) && outer.contains(inner.max); }

class RoomsBuilder {
 public:
  RoomsBuilder(const RoomsWorldOptions& o, std::mt19937& rng) : o_(o), rng_(rng) {}

  PlanRequest build() {
    walls();
    for (int j = 0; j < o_.rooms_y; ++j)
      for (int i = 0; i < o_.rooms_x; ++i) furnish(i, j);
    PlanRequest req;
    req.polygons = std::move(polygons_);
    req.radius = o_.radius;
    req.safety_radius = o_.safety_radius;
    const ObstacleField field(req.polygons, o_.radius);
    req.start = freePoint(field, 0, 0);
    req.goal = freePoint(field, o_.rooms_x - 1, o_.rooms_y - 1);
    return req;
  }

 private:
  double unit() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  double between(double lo, double hi) { return lo + (hi - lo) * unit(); }

  void add(Points2 vertices) { polygons_.push_back(Polygon{static_cast<int>(polygons_.size()), std::move(vertices)}); }
  void addRect(const Rect& r) { add(r.corners()); }
  void addBox(double x0, double y0, double x1, double y1) {
    if (x1 > x0 && y1 > y0) add({Point2(x0, y0), Point2(x1, y0), Point2(x1, y1), Point2(x0, y1)});
  }

  /// Which inner walls get a door: those of a random spanning tree of the rooms, and some more.
  std::vector<char> doors(std::vector<std::pair<int, int>>& inner) {
    const int n = o_.rooms_x * o_.rooms_y;
    for (int j = 0; j < o_.rooms_y; ++j)
      for (int i = 0; i < o_.rooms_x; ++i) {
        if (i + 1 < o_.rooms_x) inner.emplace_back(j * o_.rooms_x + i, j * o_.rooms_x + i + 1);
        if (j + 1 < o_.rooms_y) inner.emplace_back(j * o_.rooms_x + i, (j + 1) * o_.rooms_x + i);
      }
    std::vector<size_t> order(inner.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng_);
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    const auto root = [&](int a) {
      while (parent[a] != a) a = parent[a] = parent[parent[a]];
      return a;
    };
    std::vector<char> door(inner.size(), 0);
    for (size_t k : order) {
      const int a = root(inner[k].first), b = root(inner[k].second);
      if (a != b) parent[a] = b;
      door[k] = a != b || unit() < o_.extra_doors;
    }
    return door;
  }

  /// One wall along x (horizontal) or y from `from` to `to` at `at`, with a door near its middle or not. The
  /// door stays inside the rooms' free cross.
  void wall(bool horizontal, double at, double from, double to, bool door) {
    const double t = 0.5 * o_.wall_thickness;
    std::vector<std::pair<double, double>> pieces{{from - t, to + t}};
    if (door) {
      const double slack = 0.5 * std::max(0.0, o_.corridor - o_.door_width);
      const double mid = 0.5 * (from + to) + between(-slack, slack);
      pieces = {{from - t, mid - 0.5 * o_.door_width}, {mid + 0.5 * o_.door_width, to + t}};
    }
    for (const auto& [a, b] : pieces)
      if (horizontal)
        addBox(a, at - t, b, at + t);
      else
        addBox(at - t, a, at + t, b);
  }

  void walls() {
    std::vector<std::pair<int, int>> inner;
    const std::vector<char> door = doors(inner);
    std::vector<char> door_right(o_.rooms_x * o_.rooms_y, 0), door_up(o_.rooms_x * o_.rooms_y, 0);
    for (size_t k = 0; k < inner.size(); ++k)
      (inner[k].second == inner[k].first + 1 ? door_right : door_up)[inner[k].first] = door[k];
    const double s = o_.room_size;
    for (int j = 0; j < o_.rooms_y; ++j)
      for (int i = 0; i < o_.rooms_x; ++i) {
        const int room = j * o_.rooms_x + i;
        if (i == 0) wall(false, 0.0, j * s, (j + 1) * s, false);
        if (j == 0) wall(true, 0.0, i * s, (i + 1) * s, false);
        wall(false, (i + 1) * s, j * s, (j + 1) * s, door_right[room]);
        wall(true, (j + 1) * s, i * s, (i + 1) * s, door_up[room]);
      }
  }

  /// The four corners of a room outside its free cross.
  std::vector<Box2> quadrants(int i, int j) const {
    const double s = o_.room_size, t = 0.5 * o_.wall_thickness, h = 0.5 * o_.corridor;
    const double x0 = i * s + t, x1 = (i + 1) * s - t, y0 = j * s + t, y1 = (j + 1) * s - t;
    const double cx = (i + 0.5) * s, cy = (j + 0.5) * s;
    std::vector<Box2> out;
    for (const auto& [xa, xb] : {std::pair{x0, cx - h}, std::pair{cx + h, x1}})
      for (const auto& [ya, yb] : {std::pair{y0, cy - h}, std::pair{cy + h, y1}})
        if (xb > xa && yb > ya) out.push_back(Box2{Point2(xa, ya), Point2(xb, yb)});
    return out;
  }

  /// A shelf against one of the quadrant's two outer walls.
  void shelf(const Box2& q, int i, int j) {
    const double depth = between(0.3, 0.45), length = between(0.6, 1.6);
    const Point2 size = q.max - q.min;
    const bool along_x = unit() < 0.5;
    const double len = std::min(length, (along_x ? size.x() : size.y()) - 0.05);
    if (len < 0.3 || depth > (along_x ? size.y() : size.x()) - 0.05) return;
    const double cx = (i + 0.5) * o_.room_size, cy = (j + 0.5) * o_.room_size;
    Box2 b;
    if (along_x) {
      const double x = between(q.min.x(), q.max.x() - len);
      const double y = q.min.y() < cy ? q.min.y() : q.max.y() - depth;  // against the outer wall
      b = Box2{Point2(x, y), Point2(x + len, y + depth)};
    } else {
      const double y = between(q.min.y(), q.max.y() - len);
      const double x = q.min.x() < cx ? q.min.x() : q.max.x() - depth;
      b = Box2{Point2(x, y), Point2(x + depth, y + len)};
    }
    for (const Box2& other : taken_)
      if (overlaps(b, other)) return;
    taken_.push_back(b);
    addBox(b.min.x(), b.min.y(), b.max.x(), b.max.y());
  }

  /// A rectangle as one polygon or as four square legs at its corners.
  void standing(const Rect& r, double leg) {
    if (unit() >= o_.legs) {
      addRect(r);
      return;
    }
    const Point2 inset = r.half - Point2::Constant(0.5 * leg + 0.02);
    for (const Point2& sign : {Point2(-1, -1), Point2(1, -1), Point2(1, 1), Point2(-1, 1)}) {
      Rect l{r.center, Point2::Constant(0.5 * leg), r.angle};
      const Point2 u(std::cos(r.angle), std::sin(r.angle)), v(-u.y(), u.x());
      l.center = r.center + sign.x() * inset.x() * u + sign.y() * inset.y() * v;
      addRect(l);
    }
  }

  /// A table with up to four chairs, placed in the quadrant where it fits beside what is there.
  void table(const Box2& q) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      Rect top{Point2::Zero(), Point2(between(0.3, 0.6), between(0.25, 0.4)), between(-0.5, 0.5)};
      std::vector<Rect> chairs;
      const Point2 u(std::cos(top.angle), std::sin(top.angle)), v(-u.y(), u.x());
      for (const Point2& side : {Point2(1, 0), Point2(-1, 0), Point2(0, 1), Point2(0, -1)}) {
        if (unit() > 0.7) continue;
        const double seat = between(0.2, 0.23);
        const double off = (side.x() != 0.0 ? top.half.x() : top.half.y()) + 0.05 + seat;
        chairs.push_back(
            Rect{(side.x() * u + side.y() * v) * off, Point2::Constant(seat), top.angle + between(-0.3, 0.3)});
      }
      Box2 group = top.box();
      for (const Rect& c : chairs) group.extend(c.box());
      const Point2 room = (q.max - q.min) - (group.max - group.min);
      if (room.x() < 0.0 || room.y() < 0.0) continue;
      const Point2 shift = q.min - group.min + Point2(between(0.0, room.x()), between(0.0, room.y()));
      group = Box2{group.min + shift, group.max + shift};
      if (!inside(group, q) ||
          std::any_of(taken_.begin(), taken_.end(), [&](const Box2& b) { return overlaps(group, b); }))
        continue;
      taken_.push_back(group);
      top.center += shift;
      standing(top, 0.05);
      for (Rect& c : chairs) {
        c.center += shift;
        standing(c, 0.035);
      }
      return;
    }
  }

  void furnish(int i, int j) {
    taken_.clear();
    std::vector<Box2> qs = quadrants(i, j);
    if (qs.empty()) return;
    std::shuffle(qs.begin(), qs.end(), rng_);
    const int shelves = std::uniform_int_distribution<int>(0, std::max(0, o_.max_shelves))(rng_);
    for (int k = 0; k < shelves; ++k) shelf(qs[k % qs.size()], i, j);
    const int tables = std::uniform_int_distribution<int>(std::min(1, o_.max_tables), std::max(0, o_.max_tables))(rng_);
    for (int k = 0; k < tables; ++k) table(qs[(k + 1) % qs.size()]);
  }

  /// A free point of room (i, j); its centre (on the free cross) when no draw is free.
  Point2 freePoint(const ObstacleField& field, int i, int j) {
    const double s = o_.room_size, m = 0.5 * o_.wall_thickness + o_.radius;
    for (int k = 0; k < o_.endpoint_tries; ++k) {
      const Point2 p(between(i * s + m, (i + 1) * s - m), between(j * s + m, (j + 1) * s - m));
      if (field.pointFree(p, o_.radius)) return p;
    }
    return Point2((i + 0.5) * s, (j + 0.5) * s);
  }

  const RoomsWorldOptions& o_;
  std::mt19937& rng_;
  Polygons polygons_;
  std::vector<Box2> taken_;  ///< furniture of the room being furnished
};

}  // namespace

PlanRequest roomsWorld(const RoomsWorldOptions& o, std::mt19937& rng) {
  if (o.rooms_x < 1 || o.rooms_y < 1) throw std::invalid_argument("roomsWorld: rooms_x and rooms_y must be >= 1");
  if (!(o.room_size > o.wall_thickness + o.corridor) || !(o.wall_thickness > 0.0))
    throw std::invalid_argument("roomsWorld: room_size must exceed wall_thickness + corridor, wall_thickness > 0");
  if (!(o.door_width > 2.0 * o.radius) || !(o.corridor > 2.0 * o.radius))
    throw std::invalid_argument("roomsWorld: door_width and corridor must exceed the robot's diameter");
  return RoomsBuilder(o, rng).build();
}

RoomsWorldOptions roomsWorldOptionsFor(size_t vertices) {
  RoomsWorldOptions o;
  const double rooms = std::max(2.0, static_cast<double>(vertices) / kVerticesPerRoom);
  o.rooms_x = std::max(2, static_cast<int>(std::lround(std::sqrt(rooms))));
  o.rooms_y = std::max(1, static_cast<int>(std::lround(rooms / o.rooms_x)));
  return o;
}

}  // namespace depth_polygon_nav

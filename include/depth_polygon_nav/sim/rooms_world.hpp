// Indoor planning problems for benchmarks and tests: a grid of rooms with walls and doors, furnished with
// tables, chairs (four thin legs or one seat polygon) and shelves along the walls. Every room keeps a free
// cross through its middle that links its doors, and the doors join all rooms (a spanning tree of them and
// some more), so start (in the first room) and goal (in the last) are connected. Deterministic by the rng.
#pragma once

#include <random>

#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

struct RoomsWorldOptions {
  int rooms_x = 3, rooms_y = 3;
  double room_size = 5.0;        ///< m, the wall grid's spacing
  double wall_thickness = 0.12;  ///< m
  double door_width = 1.0;       ///< m
  double extra_doors = 0.3;      ///< chance of a door in a wall the spanning tree needs none in
  double corridor = 1.2;         ///< m, width of the free cross through every room
  int max_tables = 2;            ///< per room (each with up to four chairs)
  int max_shelves = 3;           ///< per room
  double legs = 0.5;             ///< chance that a table or chair stands on four legs rather than one polygon
  double radius = 0.2;
  double safety_radius = 0.0;
  int endpoint_tries = 200;  ///< attempts to draw a free start and goal in their rooms
};

PlanRequest roomsWorld(const RoomsWorldOptions& options, std::mt19937& rng);

/// Options whose world holds about `vertices` polygon vertices (the room grid grows, the rooms stay alike).
RoomsWorldOptions roomsWorldOptionsFor(size_t vertices);

/// The number of vertices of all polygons: the size the world generators are asked for.
inline size_t vertexCount(const Polygons& polygons) {
  size_t n = 0;
  for (const Polygon& p : polygons) n += p.vertices.size();
  return n;
}

}  // namespace depth_polygon_nav

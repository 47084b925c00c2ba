// dpn synthetic-room: points and true furniture footprints of the synthetic furnished room, for trying the
// polygonizer and its scoring without a sensor or simulator.
#include <iostream>

#include "depth_polygon_nav/sim/synthetic_scene.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

int runSyntheticRoom(const Args& args) {
  args.allowOnly({"out", "truth", "points", "noise", "seed", "rooms", "no-walls"});
  SyntheticSceneParams p;
  const int points = args.integer("points", 24000);
  const int rooms = args.integer("rooms", 1);
  const int seed = args.integer("seed", 1);
  p.noise_sigma = args.num("noise", p.noise_sigma);
  if (points < 0) throw UsageError("--points must be >= 0");
  if (rooms < 1) throw UsageError("--rooms must be >= 1");
  if (!(p.noise_sigma >= 0.0)) throw UsageError("--noise must be >= 0");
  p.points_per_room = static_cast<size_t>(points);
  p.rooms_x = p.rooms_y = rooms;
  p.seed = static_cast<uint32_t>(seed);
  p.walls = !args.has("no-walls");
  const SyntheticScene scene = makeSyntheticScene(p);
  io::writeJson(args.str("out"), {{"frame", "world"}, {"points", io::pointsToJson(scene.points)}});
  if (args.has("truth")) io::writeJson(args.str("truth"), {{"polygons", io::polygonsToJson(scene.furniture)}});
  std::cout << scene.points.size() << " points, " << scene.furniture.size() << " furniture footprints\n";
  return 0;
}

DPN_COMMAND_WITH_FLAGS(
    "synthetic-room", "points along the outlines of a synthetic furnished room (+ true footprints)",
    "usage: dpn synthetic-room --out points.json [--truth footprints.json] [--points N] [--noise M]\n"
    "                          [--seed S] [--rooms K] [--no-walls]\n"
    "  a 6 m x 5 m room (walls with a door gap, an L-shaped desk, a desk, two chairs, a bookcase, a bin);\n"
    "  --points N per room (default 24000) sampled uniformly along the outlines with Gaussian noise\n"
    "  --noise M (default 0.01); --rooms K tiles K x K rooms; --truth writes the furniture footprints as\n"
    "  polygons for `dpn score`; --no-walls samples the furniture only.\n",
    runSyntheticRoom, {"no-walls"});

}  // namespace
}  // namespace depth_polygon_nav::tools

// dpn plan: one planning request from a polygons file, through a planner plugin loaded by name.
#include <iostream>

#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/path_json.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/planning/planner_settings.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

const char* kUsage =
    "usage: dpn plan --polygons FILE --start X,Y --goal X,Y --radius R --out FILE\n"
    "                [--safety R2] [--planner NAME] [--time-budget S] [--max-path-length M] [planner options]\n"
    "\n"
    "Plans a collision-free path for a disc robot of radius R among the polygons (as dpn polygonize writes\n"
    "them) and writes {\"status\", \"length\", \"segments\", \"min_clearance\", \"time_ms\"} to --out.\n"
    "  --planner NAME     depth_polygon_nav/TangentVisibilityPlanner (default), depth_polygon_nav/OmplPlanner,\n"
    "                     depth_polygon_nav/GridAStarPlanner\n"
    "  --safety R2        safeguard radius of the tangent planner (thesis 4.4.4); default: off\n"
    "  --time-budget S    seconds (default 1)\n"
    "  --max-path-length M  a goal farther from the start is invalid_input (default 1000)\n"
    "Coordinates beyond 1e5 m are invalid_input with the reason, like non-finite ones.\n"
    "planner options: --ompl-planner RRTstar|PRMstar|BITstar|InformedRRTstar|RRTConnect, --resolution M (grid),\n"
    "  --safeguard true|false (tangent), --simplify true|false (OMPL), --margin M\n"
    "Exit status: 0 when a path was found, 3 when planning ended with another status (the file says which).\n";

const std::set<std::string> kStrategyKeys{"resolution", "margin", "max_cells", "simplify", "range", "safeguard"};

int runPlan(const Args& args) {
  std::set<std::string> known{"polygons", "start",   "goal",        "radius",          "out",
                              "safety",   "planner", "time-budget", "max-path-length", "ompl-planner"};
  known.insert(kStrategyKeys.begin(), kStrategyKeys.end());
  args.allowOnly(known);
  PlanRequest req;
  req.polygons = io::polygonsFromJson(io::readJson(args.str("polygons")), args.str("polygons"));
  const auto s = args.list("start", 2), g = args.list("goal", 2);
  req.start = Point2(s[0], s[1]);
  req.goal = Point2(g[0], g[1]);
  // The same settings type and checks as the Planner nodelet; a bad value is a usage error naming it.
  MapParameterSource settings_source;
  settings_source.set("robot_radius", args.str("radius"));
  if (args.has("safety")) settings_source.set("safety_radius", args.str("safety"));
  if (args.has("time-budget")) settings_source.set("time_budget", args.str("time-budget"));
  if (args.has("max-path-length")) settings_source.set("max_path_length", args.str("max-path-length"));
  try {
    PlannerSettings::from(settings_source).applyTo(req);
  } catch (const ParameterError& e) {
    throw UsageError(std::string(e.what()) + " (--radius, --safety, --time-budget, --max-path-length)");
  }
  const std::string out = args.str("out");

  MapParameterSource params;
  for (const auto& k : kStrategyKeys)
    if (args.has(k)) params.set(k, args.str(k));
  if (args.has("ompl-planner")) params.set("planner", args.str("ompl-planner"));
  StrategyLoader<PlannerStrategy> loader("depth_polygon_nav::PlannerStrategy");
  auto planner = loader.create(args.str("planner", "depth_polygon_nav/TangentVisibilityPlanner"), "planner", params);
  const PlanResult result = planner->plan(req);
  io::writeTextAtomically(out, io::planResultToJson(result).dump(2) + "\n");
  std::cout << toString(result.status);
  if (result.status == PlanStatus::kOk)
    std::cout << " length " << result.length << " m, clearance " << result.clearance << " m, "
              << result.path.pieces.size() << " pieces, " << result.stats.at("time_ms") << " ms";
  else if (!result.message.empty())
    std::cout << ": " << result.message;
  std::cout << "\n";
  return result.status == PlanStatus::kOk ? 0 : 3;
}

}  // namespace

DPN_COMMAND("plan", "plan a path among polygons (tangent visibility, OMPL or grid A*)", kUsage, runPlan);

}  // namespace depth_polygon_nav::tools

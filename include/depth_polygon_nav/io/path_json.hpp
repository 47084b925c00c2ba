// JSON form of planned paths and planning scenarios (dpn plan / benchmark-planners).
//   path:     {"status": "ok", "length": L, "segments": [{"type": "line", "from": [x, y], "to": [x, y]},
//              {"type": "arc", "center": [x, y], "radius": r, "from": [x, y], "to": [x, y], "ccw": true}],
//              "min_clearance": c, "time_ms": T}
//   scenario: {"name": "...", "polygons": [...], "start": [x, y], "goal": [x, y], "radius": r,
//              "safety_radius": R (optional)}
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "depth_polygon_nav/planning/path.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav::io {

/// Ordered as documented above (type first), so files read the way the format is written down.
nlohmann::ordered_json pathToJson(const Path& path);
/// Reads a "segments" array; malformed entries raise FileError naming `what`.
Path pathFromJson(const nlohmann::json& segments, const std::string& what = "segments");
nlohmann::ordered_json planResultToJson(const PlanResult& result);

struct Scenario {
  std::string name;
  PlanRequest request;
};
nlohmann::json scenarioToJson(const Scenario& s);
Scenario scenarioFromJson(const nlohmann::json& j, const std::string& what);

}  // namespace depth_polygon_nav::io

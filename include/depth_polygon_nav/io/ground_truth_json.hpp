// Ground-truth obstacle footprints as a polygons file (json_io.hpp format, readable by polygonsFromJson):
//   {"scene": S, "time": t, "h_min": .., "h_max": .., "frame": "world",
//    "polygons": [{"id": object index, "name": object name, "material": m, "vertices": [[x, y], ...]}, ...]}
#pragma once

#include <nlohmann/json.hpp>

#include "depth_polygon_nav/core/sim/ground_truth.hpp"

namespace depth_polygon_nav::io {

nlohmann::json groundTruthToJson(const sim::Scene& scene, double t, const sim::GroundTruthParams& params);

}  // namespace depth_polygon_nav::io

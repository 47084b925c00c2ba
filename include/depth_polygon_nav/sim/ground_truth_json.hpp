// Ground-truth obstacle footprints as a polygons file (json_io.hpp format, readable by polygonsFromJson):
//   {"scene": S, "time": t, "h_min": .., "h_max": .., "frame": "world",
//    "polygons": [{"id": object index, "name": object name, "material": m, "vertices": [[x, y], ...]}, ...],
//    "snapshots": [{"time": t_k, "polygons": [...]}, ...]}     <- only with moving obstacles and times given
#pragma once

#include <nlohmann/json.hpp>

#include "depth_polygon_nav/sim/ground_truth.hpp"

namespace depth_polygon_nav::io {

/// Footprints at run time t; `snapshot_times` (run times) add the "snapshots" list for moving scenes.
nlohmann::json groundTruthToJson(const sim::Scene& scene, double t, const sim::GroundTruthParams& params,
                                 const std::vector<double>& snapshot_times = {});

}  // namespace depth_polygon_nav::io

#include "depth_polygon_nav/sim/ground_truth_json.hpp"

#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

namespace {
nlohmann::json footprintsAt(const sim::Scene& scene, double t, const sim::GroundTruthParams& params) {
  nlohmann::json polys = nlohmann::json::array();
  for (const auto& f : sim::groundTruth(scene, t, params))
    polys.push_back({{"id", f.polygon.id},
                     {"name", f.name},
                     {"material", sim::materialName(f.material)},
                     {"vertices", pointsToJson(f.polygon.vertices)}});
  return polys;
}
}  // namespace

nlohmann::json groundTruthToJson(const sim::Scene& scene, double t, const sim::GroundTruthParams& params,
                                 const std::vector<double>& snapshot_times) {
  nlohmann::json j = {{"scene", scene.name},   {"time", t},
                      {"frame", "world"},      {"h_min", params.h_min},
                      {"h_max", params.h_max}, {"polygons", footprintsAt(scene, t, params)}};
  if (scene.hasMovingObjects() && !snapshot_times.empty()) {
    nlohmann::json snaps = nlohmann::json::array();
    for (double ts : snapshot_times) snaps.push_back({{"time", ts}, {"polygons", footprintsAt(scene, ts, params)}});
    j["snapshots"] = snaps;
  }
  return j;
}

}  // namespace depth_polygon_nav::io

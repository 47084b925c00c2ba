#include "depth_polygon_nav/io/ground_truth_json.hpp"

#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

nlohmann::json groundTruthToJson(const sim::Scene& scene, double t, const sim::GroundTruthParams& params) {
  nlohmann::json polys = nlohmann::json::array();
  for (const auto& f : sim::groundTruth(scene, t, params))
    polys.push_back({{"id", f.polygon.id},
                     {"name", f.name},
                     {"material", sim::materialName(f.material)},
                     {"vertices", pointsToJson(f.polygon.vertices)}});
  return {{"scene", scene.name}, {"time", t}, {"frame", "world"}, {"h_min", params.h_min},
          {"h_max", params.h_max}, {"polygons", polys}};
}

}  // namespace depth_polygon_nav::io

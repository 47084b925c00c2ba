// dpn score: intersection over union of our polygons against ground-truth polygons.
#include <iostream>

#include "depth_polygon_nav/sim/polygon_iou.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "command.hpp"

namespace depth_polygon_nav::tools {
namespace {

int runScore(const Args& args) {
  args.allowOnly({"polygons", "truth", "row-spacing", "out"});
  const Polygons ours = io::polygonsFromJson(io::readJson(args.str("polygons")), args.str("polygons"));
  const Polygons truth = io::polygonsFromJson(io::readJson(args.str("truth")), args.str("truth"));
  const double spacing = args.num("row-spacing", 0.005);
  if (!(spacing > 0.0)) throw UsageError("--row-spacing must be > 0");
  const AreaScore s = scoreAreas(ours, truth, spacing);
  nlohmann::json out{{"iou", s.iou},
                     {"intersection_m2", s.intersection_area},
                     {"union_m2", s.union_area},
                     {"predicted_m2", s.predicted_area},
                     {"truth_m2", s.truth_area}};
  if (args.has("out")) io::writeJson(args.str("out"), out);
  std::cout << out.dump() << "\n";
  return 0;
}

DPN_COMMAND("score", "intersection over union of polygons against ground-truth polygons",
            "usage: dpn score --polygons ours.json --truth truth.json [--row-spacing M] [--out score.json]\n"
            "  --polygons FILE    {\"polygons\": [{\"id\": i, \"vertices\": [[x, y], ...]}]} (dpn polygonize)\n"
            "  --truth FILE       the same format, e.g. the true obstacle footprints of a simulated world\n"
            "  --row-spacing M    scanline spacing of the area integration (default 0.005)\n"
            "prints and optionally writes {\"iou\", \"intersection_m2\", \"union_m2\", \"predicted_m2\",\n"
            "\"truth_m2\"}; each set's polygons are united first, so overlaps count once.\n",
            runScore);

}  // namespace
}  // namespace depth_polygon_nav::tools

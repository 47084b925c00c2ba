// The world model on disk: the stored points and the polygons last computed from them, as JSON:
//   {"format": "depth_polygon_nav/world", "version": 1, "frame": "world", "mode": "FRA",
//    "resolution": 0.01, "points": [[x, y], ...], "polygons": [{"id": i, "vertices": [[x, y], ...]}, ...]}
// Written atomically (temporary file + rename), so a reader never sees half a world.
//
// Also the input of `dpn world-model`: one frame per file, the points file `dpn project` writes plus
//   "view_footprint": {"apex": [x, y], "centre_bearing": b, "bearings": [..], "near": [..], "far": [..]}
//   "robot": [x, y]  (optional: the window centre; without it the footprint's apex, else no window)
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/world/world_model.hpp"

namespace depth_polygon_nav::io {

struct WorldFile {
  std::string frame = "world";
  Points2 points;
  Polygons polygons;
};

nlohmann::json footprintToJson(const ViewFootprint& footprint);
/// Throws FileError naming `what` for missing or non-finite fields, arrays of different lengths or
/// bearings that do not increase.
ViewFootprint footprintFromJson(const nlohmann::json& j, const std::string& what = "footprint");

/// One depth frame for the world model.
struct FrameFile {
  Points2 points;
  ViewFootprint footprint;                   ///< empty when the file has none
  Point2 robot{std::nan(""), std::nan("")};  ///< NaN when neither "robot" nor a footprint is given
};
FrameFile readFrameFile(const std::string& path);

/// Throws FileError when the file cannot be written (the previous file, if any, stays as it was).
void saveWorld(const std::string& path, const WorldModel& model, const Polygons& polygons, const std::string& frame);

/// Reads and checks the whole file; throws FileError naming the file and the problem.
WorldFile readWorldFile(const std::string& path);

/// Reads the file, then replaces the model's points with its points. On any error the model is unchanged.
WorldFile loadWorld(const std::string& path, WorldModel& model);

}  // namespace depth_polygon_nav::io

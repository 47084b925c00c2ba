// The world model on disk: the stored points and the polygons last computed from them, as JSON:
//   {"format": "depth_polygon_nav/world", "version": 1, "frame": "world", "mode": "FRA",
//    "resolution": 0.01, "points": [[x, y], ...], "polygons": [{"id": i, "vertices": [[x, y], ...]}, ...]}
// Written atomically (temporary file + rename), so a reader never sees half a world.
#pragma once

#include <string>

#include "depth_polygon_nav/core/geometry.hpp"
#include "depth_polygon_nav/core/world_model.hpp"

namespace depth_polygon_nav::io {

struct WorldFile {
  std::string frame = "world";
  Points2 points;
  Polygons polygons;
};

/// Throws FileError when the file cannot be written (the previous file, if any, stays as it was).
void saveWorld(const std::string& path, const WorldModel& model, const Polygons& polygons,
               const std::string& frame);

/// Reads and checks the whole file; throws FileError naming the file and the problem.
WorldFile readWorldFile(const std::string& path);

/// Reads the file, then replaces the model's points with its points. On any error the model is unchanged.
WorldFile loadWorld(const std::string& path, WorldModel& model);

}  // namespace depth_polygon_nav::io

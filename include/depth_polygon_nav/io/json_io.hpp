// JSON files the dpn tool reads and writes. Formats (all coordinates in metres, world frame):
//   points:   {"frame": "world", "points": [[x, y], ...], ...}
//   polygons: {"polygons": [{"id": i, "vertices": [[x, y], ...]}, ...], ...}
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav::io {

/// Thrown for unreadable or malformed files; the message names the file and what is wrong.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

nlohmann::json readJson(const std::string& path);
/// Writes atomically: a temporary file in the same directory, then rename().
void writeJson(const std::string& path, const nlohmann::json& j);
/// Writes text atomically (same scheme as writeJson).
void writeTextAtomically(const std::string& path, const std::string& text);

nlohmann::json pointsToJson(const Points2& points);
/// Reads the "points" array of a points file; non-finite or malformed entries raise FileError.
Points2 pointsFromJson(const nlohmann::json& j, const std::string& what = "points");

nlohmann::json polygonsToJson(const Polygons& polygons);
Polygons polygonsFromJson(const nlohmann::json& j, const std::string& what = "polygons");

}  // namespace depth_polygon_nav::io

#include "depth_polygon_nav/io/world_file.hpp"

#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

namespace {
constexpr const char* kFormat = "depth_polygon_nav/world";
constexpr int kVersion = 1;
}  // namespace

void saveWorld(const std::string& path, const WorldModel& model, const Polygons& polygons,
               const std::string& frame) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["frame"] = frame;
  j["mode"] = toString(model.params().mode);
  j["resolution"] = model.params().resolution;
  j["points"] = pointsToJson(model.points());
  j["polygons"] = polygonsToJson(polygons);
  writeJson(path, j);
}

WorldFile readWorldFile(const std::string& path) {
  const nlohmann::json j = readJson(path);
  const std::string where = "'" + path + "'";
  if (!j.is_object() || j.value("format", std::string()) != kFormat)
    throw FileError(where + " is not a world file (no \"format\": \"" + kFormat + "\")");
  if (!j.contains("version") || !j.at("version").is_number_integer() || j.at("version").get<int>() != kVersion)
    throw FileError(where + ": unsupported world file version (expected " + std::to_string(kVersion) + ")");
  WorldFile w;
  if (j.contains("frame")) {
    if (!j.at("frame").is_string()) throw FileError(where + ": \"frame\" is not a string");
    w.frame = j.at("frame").get<std::string>();
  }
  w.points = pointsFromJson(j, where + " points");
  w.polygons = polygonsFromJson(j, where + " polygons");
  return w;
}

WorldFile loadWorld(const std::string& path, WorldModel& model) {
  WorldFile w = readWorldFile(path);
  model.replace(w.points);
  return w;
}

}  // namespace depth_polygon_nav::io

#include "depth_polygon_nav/io/world_file.hpp"

#include <cmath>
#include <vector>

#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

namespace {
constexpr const char* kFormat = "depth_polygon_nav/world";
constexpr int kVersion = 1;
}  // namespace

void saveWorld(const std::string& path, const WorldModel& model, const Polygons& polygons, const std::string& frame) {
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

nlohmann::json footprintToJson(const ViewFootprint& f) {
  return {{"apex", {f.apex.x(), f.apex.y()}},
          {"centre_bearing", f.centre_bearing},
          {"bearings", f.bearings},
          {"near", f.near},
          {"far", f.far}};
}

namespace {
std::vector<double> finiteArray(const nlohmann::json& j, const std::string& key, const std::string& what) {
  if (!j.contains(key) || !j.at(key).is_array()) throw FileError(what + ": no \"" + key + "\" array");
  std::vector<double> out;
  for (const auto& v : j.at(key)) {
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw FileError(what + "." + key + "[" + std::to_string(out.size()) + "] is not a finite number");
    out.push_back(v.get<double>());
  }
  return out;
}

Point2 pointOf(const nlohmann::json& j, const std::string& key, const std::string& what) {
  const std::vector<double> v = finiteArray(j, key, what);
  if (v.size() != 2) throw FileError(what + "." + key + " is not an [x, y] pair");
  return Point2(v[0], v[1]);
}
}  // namespace

ViewFootprint footprintFromJson(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) throw FileError(what + " is not an object");
  ViewFootprint f;
  f.apex = pointOf(j, "apex", what);
  if (!j.contains("centre_bearing") || !j.at("centre_bearing").is_number() ||
      !std::isfinite(j.at("centre_bearing").get<double>()))
    throw FileError(what + ": \"centre_bearing\" is not a finite number");
  f.centre_bearing = j.at("centre_bearing").get<double>();
  f.bearings = finiteArray(j, "bearings", what);
  f.near = finiteArray(j, "near", what);
  f.far = finiteArray(j, "far", what);
  try {
    checkFootprint(f);
  } catch (const std::invalid_argument& e) {
    throw FileError(what + ": " + e.what());
  }
  return f;
}

FrameFile readFrameFile(const std::string& path) {
  const nlohmann::json j = readJson(path);
  const std::string where = "'" + path + "'";
  FrameFile frame;
  frame.points = pointsFromJson(j, where + " points");
  if (j.contains("view_footprint")) {
    frame.footprint = footprintFromJson(j.at("view_footprint"), where + " view_footprint");
    frame.robot = frame.footprint.apex;
  }
  if (j.contains("robot")) frame.robot = pointOf(j, "robot", where);
  return frame;
}

WorldFile loadWorld(const std::string& path, WorldModel& model) {
  WorldFile w = readWorldFile(path);
  model.replace(w.points);
  return w;
}

}  // namespace depth_polygon_nav::io

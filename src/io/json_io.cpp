#include "depth_polygon_nav/io/json_io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace depth_polygon_nav::io {

using nlohmann::json;

json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot open '" + path + "'");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw FileError("'" + path + "' is not valid JSON: " + e.what());
  }
}

void writeTextAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError("cannot write '" + path + "'");
    out << text;
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw FileError("cannot write '" + path + "'");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw FileError("cannot replace '" + path + "'");
  }
}

void writeJson(const std::string& path, const json& j) { writeTextAtomically(path, j.dump() + "\n"); }

json pointsToJson(const Points2& points) {
  json arr = json::array();
  for (const auto& p : points) arr.push_back({p.x(), p.y()});
  return arr;
}

namespace {
Point2 pointFrom(const json& v, const std::string& what, size_t index) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw FileError(what + "[" + std::to_string(index) + "] is not an [x, y] pair of numbers");
  Point2 p(v[0].get<double>(), v[1].get<double>());
  if (!isFinite(p)) throw FileError(what + "[" + std::to_string(index) + "] is not finite");
  return p;
}
}  // namespace

Points2 pointsFromJson(const json& j, const std::string& what) {
  const json* arr = &j;
  if (j.is_object()) {
    if (!j.contains("points")) throw FileError(what + ": no \"points\" array");
    arr = &j.at("points");
  }
  if (!arr->is_array()) throw FileError(what + ": \"points\" is not an array");
  Points2 out;
  out.reserve(arr->size());
  for (size_t i = 0; i < arr->size(); ++i) out.push_back(pointFrom((*arr)[i], what, i));
  return out;
}

json polygonsToJson(const Polygons& polygons) {
  json arr = json::array();
  for (const auto& poly : polygons) arr.push_back({{"id", poly.id}, {"vertices", pointsToJson(poly.vertices)}});
  return arr;
}

Polygons polygonsFromJson(const json& j, const std::string& what) {
  const json* arr = &j;
  if (j.is_object()) {
    if (!j.contains("polygons")) throw FileError(what + ": no \"polygons\" array");
    arr = &j.at("polygons");
  }
  if (!arr->is_array()) throw FileError(what + ": \"polygons\" is not an array");
  Polygons out;
  for (size_t i = 0; i < arr->size(); ++i) {
    const json& p = (*arr)[i];
    const std::string where = what + "[" + std::to_string(i) + "]";
    if (!p.is_object() || !p.contains("vertices")) throw FileError(where + " has no \"vertices\"");
    Polygon poly;
    poly.id = p.value("id", static_cast<int>(i));
    poly.vertices = pointsFromJson(p.at("vertices"), where + ".vertices");
    out.push_back(std::move(poly));
  }
  return out;
}

}  // namespace depth_polygon_nav::io

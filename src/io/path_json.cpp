#include "depth_polygon_nav/io/path_json.hpp"

#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

using nlohmann::json;

namespace {
json xy(const Point2& p) { return json::array({p.x(), p.y()}); }

Point2 readXY(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
    throw FileError(what + ": expected [x, y]");
  Point2 p(j[0].get<double>(), j[1].get<double>());
  if (!isFinite(p)) throw FileError(what + ": not finite");
  return p;
}

double readNumber(const json& j, const char* key, const std::string& what) {
  if (!j.contains(key) || !j.at(key).is_number()) throw FileError(what + ": \"" + key + "\" must be a number");
  return j.at(key).get<double>();
}
}  // namespace

nlohmann::ordered_json pathToJson(const Path& path) {
  using ojson = nlohmann::ordered_json;
  auto xy = [](const Point2& p) { return ojson::array({p.x(), p.y()}); };
  ojson segs = ojson::array();
  for (const auto& piece : path.pieces) {
    ojson j;
    if (const auto* s = std::get_if<Segment>(&piece)) {
      j["type"] = "line";
      j["from"] = xy(s->from);
      j["to"] = xy(s->to);
    } else {
      const auto& a = std::get<Arc>(piece);
      j["type"] = "arc";
      j["center"] = xy(a.center);
      j["radius"] = a.radius;
      j["from"] = xy(a.from);
      j["to"] = xy(a.to);
      j["ccw"] = a.ccw;
    }
    segs.push_back(j);
  }
  return segs;
}

Path pathFromJson(const json& segments, const std::string& what) {
  if (!segments.is_array()) throw FileError(what + ": not an array");
  Path path;
  for (size_t i = 0; i < segments.size(); ++i) {
    const json& s = segments[i];
    const std::string w = what + "[" + std::to_string(i) + "]";
    if (!s.is_object() || !s.contains("type")) throw FileError(w + ": no \"type\"");
    const std::string type = s.at("type").is_string() ? s.at("type").get<std::string>() : "";
    if (!s.contains("from") || !s.contains("to")) throw FileError(w + ": needs \"from\" and \"to\"");
    const Point2 from = readXY(s.at("from"), w + ".from"), to = readXY(s.at("to"), w + ".to");
    if (type == "line") {
      path.pieces.emplace_back(Segment{from, to});
    } else if (type == "arc") {
      if (!s.contains("center") || !s.contains("ccw") || !s.at("ccw").is_boolean())
        throw FileError(w + ": an arc needs \"center\", \"radius\" and boolean \"ccw\"");
      path.pieces.emplace_back(
          Arc{readXY(s.at("center"), w + ".center"), readNumber(s, "radius", w), from, to, s.at("ccw").get<bool>()});
    } else {
      throw FileError(w + ": type must be \"line\" or \"arc\"");
    }
  }
  return path;
}

nlohmann::ordered_json planResultToJson(const PlanResult& r) {
  nlohmann::ordered_json j;
  j["status"] = toString(r.status);
  j["length"] = r.length;
  j["segments"] = pathToJson(r.path);
  j["min_clearance"] =
      r.status == PlanStatus::kOk ? nlohmann::ordered_json(r.clearance) : nlohmann::ordered_json(nullptr);
  j["time_ms"] = r.stats.count("time_ms") ? r.stats.at("time_ms") : 0.0;
  return j;
}

json scenarioToJson(const Scenario& s) {
  json j = polygonsToJson(s.request.polygons);
  j["name"] = s.name;
  j["start"] = xy(s.request.start);
  j["goal"] = xy(s.request.goal);
  j["radius"] = s.request.radius;
  j["safety_radius"] = s.request.safety_radius;
  return j;
}

Scenario scenarioFromJson(const json& j, const std::string& what) {
  Scenario s;
  if (!j.is_object()) throw FileError(what + ": not a JSON object");
  s.name = j.contains("name") && j.at("name").is_string() ? j.at("name").get<std::string>() : what;
  s.request.polygons = polygonsFromJson(j, what);
  if (!j.contains("start") || !j.contains("goal")) throw FileError(what + ": needs \"start\" and \"goal\"");
  s.request.start = readXY(j.at("start"), what + ".start");
  s.request.goal = readXY(j.at("goal"), what + ".goal");
  s.request.radius = readNumber(j, "radius", what);
  s.request.safety_radius = j.contains("safety_radius") ? readNumber(j, "safety_radius", what) : 0.0;
  return s;
}

}  // namespace depth_polygon_nav::io

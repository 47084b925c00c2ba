#include "depth_polygon_nav/sim/sim_yaml.hpp"

#include "depth_polygon_nav/perception/camera_model.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

namespace depth_polygon_nav::io {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
using sim::Shape;

/// A YAML map with a name for error messages; every read key is remembered so leftovers can be reported.
class Entry {
 public:
  Entry(const YAML::Node& node, std::string what) : node_(node), what_(std::move(what)) {
    if (!node_.IsMap()) fail("is not a map");
  }
  [[noreturn]] void fail(const std::string& msg) const { throw FileError(what_ + ": " + msg); }
  void rename(std::string what) { what_ = std::move(what); }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) {
    used_.insert(key);
    return node_[key];
  }
  double num(const std::string& key, std::optional<double> fallback = std::nullopt) {
    YAML::Node n = get(key);
    if (!n) {
      if (fallback) return *fallback;
      fail("'" + key + "' is required");
    }
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail("'" + key + "' is not a number");
    }
    if (!std::isfinite(v)) fail("'" + key + "' is not finite");
    return v;
  }
  std::string str(const std::string& key, const std::string& fallback) {
    YAML::Node n = get(key);
    if (!n) return fallback;
    if (!n.IsScalar()) fail("'" + key + "' is not a string");
    return n.as<std::string>();
  }
  bool flag(const std::string& key, bool fallback) {
    YAML::Node n = get(key);
    if (!n) return fallback;
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail("'" + key + "' is not true/false");
    }
  }
  std::vector<double> numbers(const std::string& key, size_t count) {
    YAML::Node n = get(key);
    if (!n) fail("'" + key + "' is required");
    return numbersOf(n, "'" + key + "'", count);
  }
  std::vector<double> numbersOf(const YAML::Node& n, const std::string& name, size_t count) const {
    if (!n.IsSequence() || n.size() != count) fail(name + " needs " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (const auto& v : n) {
      try {
        out.push_back(v.as<double>());
      } catch (const YAML::Exception&) {
        fail(name + " holds something that is not a number");
      }
      if (!std::isfinite(out.back())) fail(name + " holds a non-finite number");
    }
    return out;
  }
  Point2 point(const std::string& key) {
    auto v = numbers(key, 2);
    return Point2(v[0], v[1]);
  }
  void finish() const {
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!used_.count(k)) fail("unknown key '" + k + "'");
    }
  }

 private:
  YAML::Node node_;
  std::string what_;
  std::set<std::string> used_;
};

YAML::Node parse(const std::string& text, const std::string& what) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(what + " is not valid YAML: " + e.what());
  }
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot open '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

sim::Material material(Entry& e) {
  const std::string m = e.str("material", "normal");
  if (m == "normal") return sim::Material::kNormal;
  if (m == "dark") return sim::Material::kDark;
  if (m == "bright") return sim::Material::kBright;
  e.fail("material '" + m + "' is not normal, dark or bright");
}

double positive(Entry& e, const std::string& key, std::optional<double> fallback = std::nullopt) {
  const double v = e.num(key, fallback);
  if (!(v > 0)) e.fail("'" + key + "' must be positive");
  return v;
}

/// Parts in the object frame (origin = the object's center on the floor) for each object type.
sim::Shapes partsOf(const std::string& type, Entry& e, sim::SceneObject& obj) {
  sim::Shapes p;
  if (type == "wall") {
    const Point2 a = e.point("from"), b = e.point("to");
    const double len = (b - a).norm();
    if (!(len > 0)) e.fail("'from' and 'to' are the same point");
    obj.position = (a + b) / 2;
    obj.yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    p.push_back(Shape::box({0, 0}, len, positive(e, "thickness", 0.1), 0, positive(e, "height", 2.5)));
  } else if (type == "box") {
    auto s = e.numbers("size", 3);
    const double z = e.num("z", 0.0);
    p.push_back(Shape::box({0, 0}, s[0], s[1], z, z + s[2]));
  } else if (type == "cylinder" || type == "person") {
    const double z = e.num("z", 0.0);
    const double r = positive(e, "radius", type == "person" ? 0.22 : std::optional<double>());
    p.push_back(
        Shape::cylinder({0, 0}, r, z, z + positive(e, "height", type == "person" ? 1.75 : std::optional<double>())));
  } else if (type == "table") {
    auto s = e.numbers("size", 2);
    const double h = positive(e, "height", 0.75), top = positive(e, "top", 0.04), leg = positive(e, "leg", 0.05);
    p.push_back(Shape::box({0, 0}, s[0], s[1], h - top, h));
    for (int i = 0; i < 4; ++i) {
      const double x = ((i & 1) ? 1 : -1) * (s[0] / 2 - leg), y = ((i & 2) ? 1 : -1) * (s[1] / 2 - leg);
      p.push_back(Shape::box({x, y}, leg, leg, 0, h - top));
    }
  } else if (type == "chair") {
    const double seat = positive(e, "seat", 0.45), sh = positive(e, "seat_height", 0.45);
    const double back = positive(e, "back_height", 0.9), leg = 0.04, board = 0.04;
    p.push_back(Shape::box({0, 0}, seat, seat, sh - board, sh));
    for (int i = 0; i < 4; ++i) {
      const double x = ((i & 1) ? 1 : -1) * (seat / 2 - leg), y = ((i & 2) ? 1 : -1) * (seat / 2 - leg);
      p.push_back(Shape::box({x, y}, leg, leg, 0, sh - board));
    }
    if (back > sh) p.push_back(Shape::box({-seat / 2 + board / 2, 0}, board, seat, sh, back));
  } else if (type == "shelf") {
    auto s = e.numbers("size", 3);
    const double board = 0.02;
    const int boards = static_cast<int>(e.num("boards", 5.0));
    if (boards < 2) e.fail("'boards' must be at least 2 (bottom and top)");
    p.push_back(Shape::box({-s[0] / 2 + board / 2, 0}, board, s[1], 0, s[2]));  // back
    p.push_back(Shape::box({0, -s[1] / 2 + board / 2}, s[0], board, 0, s[2]));  // sides
    p.push_back(Shape::box({0, s[1] / 2 - board / 2}, s[0], board, 0, s[2]));
    for (int i = 0; i < boards; ++i) {
      const double z = (s[2] - board) * i / (boards - 1);
      p.push_back(Shape::box({0, 0}, s[0], s[1] - 2 * board, z, z + board));
    }
  } else if (type == "hanging") {
    auto s = e.numbers("size", 2);
    const double z0 = e.num("z_min"), z1 = e.num("z_max");
    if (!(z1 > z0 && z0 >= 0)) e.fail("needs 0 <= z_min < z_max");
    p.push_back(Shape::box({0, 0}, s[0], s[1], z0, z1));
  } else {
    e.fail("unknown type '" + type + "' (wall, box, cylinder, table, chair, shelf, hanging, person)");
  }
  return p;
}

sim::Motion motionOf(const YAML::Node& node, const std::string& what) {
  Entry e(node, what + ".motion");
  sim::Motion m;
  YAML::Node wp = e.get("waypoints");
  if (!wp || !wp.IsSequence() || wp.size() < 2) e.fail("'waypoints' needs at least two [x, y] points");
  for (size_t i = 0; i < wp.size(); ++i) {
    auto v = e.numbersOf(wp[i], "waypoints[" + std::to_string(i) + "]", 2);
    m.waypoints.emplace_back(v[0], v[1]);
  }
  m.speed = positive(e, "speed");
  m.start_time = e.num("start_time", 0.0);
  const std::string mode = e.str("mode", "back_and_forth");
  if (mode == "once")
    m.mode = sim::Motion::Mode::kOnce;
  else if (mode == "loop")
    m.mode = sim::Motion::Mode::kLoop;
  else if (mode == "back_and_forth")
    m.mode = sim::Motion::Mode::kBackAndForth;
  else
    e.fail("mode '" + mode + "' is not once, loop or back_and_forth");
  e.finish();
  return m;
}
}  // namespace

sim::Scene sceneFromYamlText(const std::string& text, const std::string& what) {
  YAML::Node root = parse(text, what);
  Entry top(root, what);
  sim::Scene scene;
  scene.name = top.str("name", "scene");
  top.str("description", "");
  scene.floor_height = top.num("floor_height", 0.0);
  YAML::Node objs = top.get("objects");
  if (!objs || !objs.IsSequence()) top.fail("'objects' must be a list");
  for (size_t i = 0; i < objs.size(); ++i) {
    Entry e(objs[i], what + ": objects[" + std::to_string(i) + "]");
    sim::SceneObject obj;
    obj.type = e.str("type", "");
    if (obj.type.empty()) e.fail("'type' is required");
    obj.name = e.str("name", obj.type + "_" + std::to_string(i));
    const std::string where = what + ": object '" + obj.name + "'";
    e.rename(where);
    Entry& named = e;
    if (named.has("motion")) obj.motion = motionOf(named.get("motion"), where);
    if (obj.type != "wall") {
      obj.position =
          named.has("center") || obj.motion.waypoints.empty() ? named.point("center") : obj.motion.waypoints.front();
      obj.yaw = named.num("yaw_deg", 0.0) * kDeg;
    }
    const sim::Material mat = material(named);
    obj.parts = partsOf(obj.type, named, obj);
    for (auto& p : obj.parts) p.material = mat;
    named.finish();
    scene.objects.push_back(std::move(obj));
  }
  top.finish();
  try {
    scene.validate();
  } catch (const InputError& ex) {
    throw FileError(what + ": " + ex.what());
  }
  return scene;
}

sim::Scene loadScene(const std::string& path) { return sceneFromYamlText(readText(path), "'" + path + "'"); }

sim::Script scriptFromYamlText(const std::string& text, const std::string& what) {
  YAML::Node root = parse(text, what);
  Entry top(root, what);
  sim::Script s;
  s.name = top.str("name", "script");
  top.str("description", "");
  top.str("scene", "");
  try {
    s.drive = sim::driveModeFromString(top.str("drive", "differential"));
  } catch (const InputError& ex) {
    top.fail(ex.what());
  }
  s.start_time = top.num("start_time", 10.0);
  if (top.has("start")) {
    Entry st(top.get("start"), what + ": start");
    s.start.x = st.num("x", 0.0);
    s.start.y = st.num("y", 0.0);
    s.start.yaw = st.num("yaw_deg", 0.0) * kDeg;
    st.finish();
  }
  if (top.has("head")) {
    Entry h(top.get("head"), what + ": head");
    s.start_pan = h.num("pan_deg", 0.0) * kDeg;
    s.start_tilt = h.num("tilt_deg", 0.0) * kDeg;
    h.finish();
  }
  if (top.has("rates")) {
    Entry r(top.get("rates"), what + ": rates");
    s.rates.pose = r.num("pose", s.rates.pose);
    s.rates.joint_states = r.num("joint_states", s.rates.joint_states);
    s.rates.scan = r.num("scan", s.rates.scan);
    s.rates.depth = r.num("depth", s.rates.depth);
    r.finish();
  }
  YAML::Node segs = top.get("segments");
  if (!segs || !segs.IsSequence()) top.fail("'segments' must be a list");
  for (size_t i = 0; i < segs.size(); ++i) {
    Entry e(segs[i], what + ": segments[" + std::to_string(i) + "]");
    sim::ScriptSegment seg;
    seg.duration = positive(e, "duration");
    seg.cmd.vx = e.num("vx", 0.0);
    seg.cmd.vy = e.num("vy", 0.0);
    seg.cmd.wz = e.num("wz_deg", 0.0) * kDeg;
    if (e.has("pan_deg")) seg.pan = e.num("pan_deg") * kDeg;
    if (e.has("tilt_deg")) seg.tilt = e.num("tilt_deg") * kDeg;
    seg.depth_rate = e.num("depth_rate", -1.0);
    seg.snapshot = e.flag("snapshot", false);
    e.finish();
    s.segments.push_back(seg);
  }
  top.finish();
  try {
    s.validate();
  } catch (const InputError& ex) {
    throw FileError(what + ": " + ex.what());
  }
  return s;
}

sim::Script loadScript(const std::string& path) { return scriptFromYamlText(readText(path), "'" + path + "'"); }

}  // namespace depth_polygon_nav::io

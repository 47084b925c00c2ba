// One source of defaults: every parameter of every cfg/*.cfg has the default of the config/*.yaml the launch
// files load for that nodelet; one the yaml leaves out has the default of the struct the nodelet reads it
// into. The avoidance structs, read by the nodelet alone, also keep the yaml's values (the other stages'
// structs are the dpn tool's defaults, which its help documents).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <vector>

#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/grid/grid_fusion.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"

namespace fs = std::filesystem;
using namespace depth_polygon_nav;

namespace {

const fs::path kRoot(DPN_SOURCE_DIR);

struct CfgParameter {
  std::string name, type, value;  ///< value as written in the cfg: 1.5, True, "FRA"
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The parameters a dynamic_reconfigure generator adds: X.add("name", type, level, "description", default, ...).
std::vector<CfgParameter> cfgParameters(const fs::path& cfg) {
  static const std::regex add(R"re(\.add\(\s*"(\w+)"\s*,\s*(\w+)\s*,\s*[^,]+,\s*"[^"]*"\s*,\s*("[^"]*"|[^,\s)]+))re");
  const std::string text = readFile(cfg);
  std::vector<CfgParameter> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), add); it != std::sregex_iterator(); ++it)
    out.push_back({(*it)[1], (*it)[2], (*it)[3]});
  return out;
}

/// Every scalar under `node`, by its path ("kinect/p_hit").
void flatten(const YAML::Node& node, const std::string& prefix, std::map<std::string, YAML::Node>& out) {
  if (node.IsMap()) {
    for (const auto& kv : node) flatten(kv.second, prefix + kv.first.as<std::string>() + "/", out);
  } else if (node.IsScalar()) {
    out[prefix.substr(0, prefix.size() - 1)] = node;
  }
}

/// Where a cfg name lives in a nodelet's yaml: the key itself; a path whose '/' the cfg writes as '_'
/// (kinect_p_hit is kinect/p_hit); or the one leaf of that name (eps is dbscan_clustering/eps, seeded from there).
std::optional<std::string> yamlKeyOf(const std::string& name, const std::map<std::string, YAML::Node>& yaml) {
  if (yaml.count(name)) return name;
  std::vector<std::string> leaves;
  for (const auto& [key, node] : yaml) {
    std::string flat = key;
    std::replace(flat.begin(), flat.end(), '/', '_');
    if (flat == name) return key;
    const size_t slash = key.rfind('/');
    if (slash != std::string::npos && key.substr(slash + 1) == name) leaves.push_back(key);
  }
  if (leaves.size() == 1) return leaves.front();
  return std::nullopt;
}

/// The cfg default equals the value: same number, same bool, same string.
bool sameValue(const CfgParameter& p, const std::string& value) {
  if (p.type == "bool_t") return (p.value == "True") == (value == "true" || value == "True");
  if (p.type == "str_t") return p.value == "\"" + value + "\"";
  return std::stod(p.value) == std::stod(value);
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// A nodelet's cfg and the yaml (and section) its launch file loads into its private namespace.
struct Stage {
  std::string cfg, yaml, section;
};
const std::vector<Stage> kStages = {
    {"Avoidance.cfg", "avoidance.yaml", ""},
    {"DepthToPoints.cfg", "depth_front_end.yaml", "depth_to_points"},
    {"GridFusion.cfg", "grid_fusion.yaml", "grid_fusion"},
    {"Planner.cfg", "planner.yaml", ""},
    {"Polygonizer.cfg", "world_model.yaml", "polygonizer"},
    {"WorldModel.cfg", "world_model.yaml", "world_model"},
};

std::map<std::string, YAML::Node> yamlOf(const Stage& stage) {
  YAML::Node root = YAML::LoadFile((kRoot / "config" / stage.yaml).string());
  if (!stage.section.empty()) root = root[stage.section];
  std::map<std::string, YAML::Node> flat;
  flatten(root, "", flat);
  return flat;
}

/// Defaults of the cfg parameters a yaml leaves out: the struct the nodelet reads them into.
std::map<std::string, std::string> structDefaultsOf(const std::string& cfg) {
  if (cfg == "DepthToPoints.cfg")
    return {{"max_image_pixels", std::to_string(DepthProjectionParams{}.max_image_pixels)}};
  // The cfg cannot hold NaN: its 0 is the struct's unset (the laser's range_max).
  if (cfg == "GridFusion.cfg") {
    const double range_max = VirtualScanParams{}.range_max;
    return {{"virtual_scan_range_max", std::isnan(range_max) ? "0" : number(range_max)}};
  }
  return {};
}

TEST(ParameterDefaults, EveryCfgHasItsYaml) {
  for (const auto& entry : fs::directory_iterator(kRoot / "cfg")) {
    const std::string name = entry.path().filename().string();
    const bool known = std::any_of(kStages.begin(), kStages.end(), [&](const Stage& s) { return s.cfg == name; });
    EXPECT_TRUE(known) << "cfg/" << name << ": add the yaml its launch file loads to kStages";
  }
}

TEST(ParameterDefaults, ReadsTheCfgAndYamlItChecks) {
  const std::vector<CfgParameter> avoidance = cfgParameters(kRoot / "cfg/Avoidance.cfg");
  ASSERT_GE(avoidance.size(), 10u);
  EXPECT_EQ(avoidance.front().name, "max_linear");
  const auto world = cfgParameters(kRoot / "cfg/WorldModel.cfg");
  ASSERT_FALSE(world.empty());
  EXPECT_EQ(world.front().name, "mode");
  EXPECT_EQ(world.front().value, "\"FRA\"");
  const std::map<std::string, YAML::Node> grid = yamlOf(kStages[2]);
  EXPECT_EQ(yamlKeyOf("kinect_p_hit", grid), "kinect/p_hit");
  EXPECT_EQ(yamlKeyOf("laser_max_range", grid), "laser_max_range");
  EXPECT_EQ(yamlKeyOf("eps", yamlOf(kStages[4])), "dbscan_clustering/eps");
  EXPECT_FALSE(yamlKeyOf("p_hit", grid));  // kinect/ and laser/: ambiguous, not guessed
  CfgParameter flag{"f", "bool_t", "False"}, mode{"m", "str_t", "\"FRA\""}, number{"n", "double_t", "0.05"};
  EXPECT_TRUE(sameValue(flag, "false"));
  EXPECT_FALSE(sameValue(flag, "true"));
  EXPECT_TRUE(sameValue(mode, "FRA"));
  EXPECT_FALSE(sameValue(mode, "AWR"));
  EXPECT_TRUE(sameValue(number, "5e-2"));
  EXPECT_FALSE(sameValue(number, "0"));
}

TEST(ParameterDefaults, CfgDefaultsAreTheYamlsOrTheStructs) {
  for (const Stage& stage : kStages) {
    const std::vector<CfgParameter> params = cfgParameters(kRoot / "cfg" / stage.cfg);
    EXPECT_FALSE(params.empty()) << stage.cfg << ": no gen.add(...) found";
    const std::map<std::string, YAML::Node> yaml = yamlOf(stage);
    const std::map<std::string, std::string> structs = structDefaultsOf(stage.cfg);
    for (const CfgParameter& p : params) {
      const std::string where = "cfg/" + stage.cfg + " " + p.name + " = " + p.value;
      if (const auto key = yamlKeyOf(p.name, yaml)) {
        const std::string value = yaml.at(*key).as<std::string>();
        EXPECT_TRUE(sameValue(p, value)) << where << ", config/" << stage.yaml << " "
                                         << (stage.section.empty() ? "" : stage.section + "/") << *key << " = "
                                         << value;
      } else if (structs.count(p.name)) {
        EXPECT_TRUE(sameValue(p, structs.at(p.name))) << where << ", the struct's default " << structs.at(p.name);
      } else {
        ADD_FAILURE() << where << ": not in config/" << stage.yaml << "; add it there (the launch files' defaults)";
      }
    }
  }
}

TEST(ParameterDefaults, AvoidanceStructsKeepTheYamlsValues) {
  const SupervisorParams s;
  const FollowerParams& f = s.follower;
  const std::map<std::string, double> defaults = {
      {"robot_radius", s.robot_radius},
      {"margin", s.margin},
      {"check_distance", s.check_distance},
      {"clear_time", s.clear_time},
      {"replan_timeout", s.replan_timeout},
      {"stopped_speed", s.stopped_speed},
      {"yaw_goal_tolerance", s.yaw_goal_tolerance},
      {"wait_time", s.wait_time},
      {"prediction_time", s.prediction_time},
      {"lookahead", f.lookahead},
      {"corner_cut", f.corner_cut},
      {"max_linear", f.max_linear},
      {"max_angular", f.max_angular},
      {"max_linear_accel", f.max_linear_accel},
      {"max_angular_accel", f.max_angular_accel},
      {"xy_goal_tolerance", f.goal_tolerance},
      {"rotate_in_place_angle", f.rotate_in_place_angle},
      {"sample_spacing", f.sample_spacing},
      {"search_window", f.search_window},
  };
  const std::map<std::string, YAML::Node> yaml = yamlOf(kStages[0]);
  for (const auto& [name, value] : defaults) {
    if (!yaml.count(name)) continue;  // a setting the yaml does not ship: the struct's is the only default
    EXPECT_EQ(value, yaml.at(name).as<double>()) << "SupervisorParams " << name << " = " << value
                                                 << ", config/avoidance.yaml " << yaml.at(name).as<std::string>();
  }
}

}  // namespace

// The obstacle tracker's settings: read from a ParameterSource under one prefix, refused with the parameter's
// name when bad, the same defaults in the struct, the yamls and the cfgs, and in effect once set.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/tracking/obstacle_tracker.hpp"

using namespace depth_polygon_nav;

namespace {

const std::map<std::string, double TrackerParams::*> kFields{
    {"tracker_cell_size", &TrackerParams::cell_size}, {"tracker_max_object_size", &TrackerParams::max_object_size},
    {"tracker_max_speed", &TrackerParams::max_speed}, {"tracker_min_speed", &TrackerParams::min_speed},
    {"tracker_history", &TrackerParams::history},     {"tracker_coast_time", &TrackerParams::coast_time}};

/// The message of the ParameterError `from` throws for `values`, or "" when it accepts them.
std::string refusal(const std::map<std::string, std::string>& values) {
  try {
    TrackerParams::from(MapParameterSource(values));
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

/// A square of points of side `side`, centred on `centre`, one every 5 cm.
Points2 square(const Point2& centre, double side) {
  Points2 out;
  for (double x = -side / 2; x <= side / 2 + 1e-9; x += 0.05)
    for (double y = -side / 2; y <= side / 2 + 1e-9; y += 0.05) out.push_back(centre + Point2(x, y));
  return out;
}

/// The default of `name` in a cfg file (gen.add("name", type, level, "description", default, ...)).
double cfgDefault(const std::string& cfg, const std::string& name) {
  std::ifstream in(std::string(DPN_SOURCE_DIR) + "/cfg/" + cfg);
  std::stringstream text;
  text << in.rdbuf();
  const std::regex add("gen\\.add\\(\"" + name + "\",\\s*\\w+,\\s*\\d+,\\s*\"[^\"]*\",\\s*([-0-9.e]+)");
  std::smatch m;
  const std::string s = text.str();
  if (!std::regex_search(s, m, add)) return std::nan("");
  return std::stod(m[1]);
}

}  // namespace

TEST(TrackerParams, MissingKeysKeepTheDefaultsAndEveryKeyIsRead) {
  const TrackerParams defaults;
  const TrackerParams none = TrackerParams::from(NoParameters());
  for (const auto& [name, field] : kFields) EXPECT_EQ(none.*field, defaults.*field) << name;
  EXPECT_EQ(defaults.cell_size, 0.1);
  EXPECT_EQ(defaults.min_speed, 0.3);
  EXPECT_EQ(defaults.max_object_size, 1.0);

  const TrackerParams set = TrackerParams::from(MapParameterSource({{"tracker_cell_size", "0.2"},
                                                                    {"tracker_max_object_size", "1.5"},
                                                                    {"tracker_max_speed", "3.0"},
                                                                    {"tracker_min_speed", "0.4"},
                                                                    {"tracker_history", "0.7"},
                                                                    {"tracker_coast_time", "2.0"}}));
  EXPECT_EQ(set.cell_size, 0.2);
  EXPECT_EQ(set.max_object_size, 1.5);
  EXPECT_EQ(set.max_speed, 3.0);
  EXPECT_EQ(set.min_speed, 0.4);
  EXPECT_EQ(set.history, 0.7);
  EXPECT_EQ(set.coast_time, 2.0);
  // Keys without the prefix belong to other stages (the world model's resolution, the planner's cell size).
  const MapParameterSource unprefixed({{"cell_size", "0.5"}, {"min_speed", "1.0"}});
  EXPECT_EQ(TrackerParams::from(unprefixed).cell_size, 0.1);
  EXPECT_EQ(TrackerParams::from(unprefixed).min_speed, 0.3);
}

TEST(TrackerParams, ABadValueIsRefusedNamingItsParameter) {
  for (const auto& [name, field] : kFields) {
    for (const char* bad : {"0", "-0.1", "nan", "inf"}) {
      const std::string why = refusal({{name, bad}});
      EXPECT_NE(why.find(name), std::string::npos) << name << "=" << bad << ": " << why;
      TrackerParams p;
      p.*field = std::stod(bad);
      EXPECT_THROW(p.validate(), ParameterError) << name << "=" << bad;
      EXPECT_THROW(ObstacleTracker{p}, ParameterError) << name << "=" << bad;
    }
  }
  // Not a number at all: the source names the key.
  EXPECT_NE(refusal({{"tracker_history", "half a second"}}).find("tracker_history"), std::string::npos);
  // Nothing could be seen moving when the slowest walker is faster than the fastest.
  const std::string why = refusal({{"tracker_min_speed", "3.0"}});
  EXPECT_NE(why.find("tracker_min_speed"), std::string::npos) << why;
  EXPECT_NE(why.find("tracker_max_speed"), std::string::npos) << why;
  EXPECT_EQ(refusal({{"tracker_min_speed", "3.0"}, {"tracker_max_speed", "4.0"}}), "");
}

TEST(TrackerParams, TheYamlsAndTheCfgsHaveTheStructsDefaults) {
  const TrackerParams defaults;
  const YAML::Node avoidance = YAML::LoadFile(std::string(DPN_SOURCE_DIR) + "/config/avoidance.yaml");
  const YAML::Node world = YAML::LoadFile(std::string(DPN_SOURCE_DIR) + "/config/world_model.yaml")["world_model"];
  for (const auto& [name, field] : kFields) {
    ASSERT_TRUE(avoidance[name]) << name << " is not in config/avoidance.yaml";
    ASSERT_TRUE(world[name]) << name << " is not in config/world_model.yaml";
    EXPECT_EQ(avoidance[name].as<double>(), defaults.*field) << name;
    EXPECT_EQ(world[name].as<double>(), defaults.*field) << name;
  }
  // The ones tuned while watching rviz are live in both nodelets.
  for (const char* name : {"tracker_cell_size", "tracker_min_speed", "tracker_max_object_size"}) {
    EXPECT_EQ(cfgDefault("Avoidance.cfg", name), defaults.*kFields.at(name)) << name;
    EXPECT_EQ(cfgDefault("WorldModel.cfg", name), defaults.*kFields.at(name)) << name;
  }
}

TEST(TrackerParams, NewSettingsApplyFromTheNextUpdateAndABadOneLeavesTheTrackerAsItWas) {
  // A 1.4 m box moving at 0.6 m/s is too big to be someone with the defaults, and someone with a larger
  // max_object_size; its track is kept across the change.
  ObstacleTracker tracker;
  Points2 v;
  for (int k = 0; k <= 15; ++k) v = tracker.update(square({2.0, 0.6 * k / 30.0}, 1.4), k / 30.0);
  EXPECT_TRUE(v.front().isZero());
  EXPECT_EQ(tracker.tracks(), 0u);

  TrackerParams bigger;
  bigger.max_object_size = 2.5;
  tracker.setParams(bigger);
  EXPECT_EQ(tracker.params().max_object_size, 2.5);
  for (int k = 16; k <= 45; ++k) v = tracker.update(square({2.0, 0.6 * k / 30.0}, 1.4), k / 30.0);
  EXPECT_NEAR(v.front().y(), 0.6, 0.05);
  EXPECT_NEAR(v.front().x(), 0.0, 0.05);
  EXPECT_EQ(tracker.tracks(), 1u);

  // Faster than min_speed no more: static from the next update on; the track itself stays.
  TrackerParams slow = bigger;
  slow.min_speed = 0.8;
  tracker.setParams(slow);
  EXPECT_EQ(tracker.tracks(), 1u);
  for (int k = 46; k <= 75; ++k) v = tracker.update(square({2.0, 0.6 * k / 30.0}, 1.4), k / 30.0);
  EXPECT_TRUE(v.front().isZero());

  TrackerParams bad = slow;
  bad.history = -1.0;
  EXPECT_THROW(tracker.setParams(bad), ParameterError);
  EXPECT_EQ(tracker.params().history, slow.history);
  EXPECT_EQ(tracker.params().min_speed, 0.8);
}

// The avoidance supervisor's settings: every one read by name into its own field, every bad value refused naming
// it, the defaults those of config/avoidance.yaml, and the walkers' settings used where they apply.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/avoidance/motion_prediction.hpp"

using namespace depth_polygon_nav;

namespace {

/// Answers nothing (every reader falls back to its defaults) and notes every key asked for.
class KeyRecorder : public ParameterSource {
 public:
  std::optional<double> getDouble(const std::string& key) const override { return note(key); }
  std::optional<int> getInt(const std::string& key) const override { return note(key); }
  std::optional<bool> getBool(const std::string& key) const override { return note(key); }
  std::optional<std::string> getString(const std::string& key) const override { return note(key); }
  mutable std::set<std::string> keys;

 private:
  std::nullopt_t note(const std::string& key) const {
    keys.insert(key);
    return std::nullopt;
  }
};

using Field = std::function<double(const SupervisorParams&)>;

/// Every name SupervisorParams::from reads, with the field it sets.
const std::map<std::string, Field>& fields() {
  static const std::map<std::string, Field> table = {
      {"lookahead", [](const SupervisorParams& p) { return p.follower.lookahead; }},
      {"corner_cut", [](const SupervisorParams& p) { return p.follower.corner_cut; }},
      {"max_linear", [](const SupervisorParams& p) { return p.follower.max_linear; }},
      {"max_angular", [](const SupervisorParams& p) { return p.follower.max_angular; }},
      {"max_linear_accel", [](const SupervisorParams& p) { return p.follower.max_linear_accel; }},
      {"max_angular_accel", [](const SupervisorParams& p) { return p.follower.max_angular_accel; }},
      {"goal_tolerance", [](const SupervisorParams& p) { return p.follower.goal_tolerance; }},
      {"xy_goal_tolerance", [](const SupervisorParams& p) { return p.follower.goal_tolerance; }},
      {"rotate_in_place_angle", [](const SupervisorParams& p) { return p.follower.rotate_in_place_angle; }},
      {"sample_spacing", [](const SupervisorParams& p) { return p.follower.sample_spacing; }},
      {"search_window", [](const SupervisorParams& p) { return p.follower.search_window; }},
      {"robot_radius", [](const SupervisorParams& p) { return p.robot_radius; }},
      {"margin", [](const SupervisorParams& p) { return p.margin; }},
      {"check_distance", [](const SupervisorParams& p) { return p.check_distance; }},
      {"clear_time", [](const SupervisorParams& p) { return p.clear_time; }},
      {"replan_timeout", [](const SupervisorParams& p) { return p.replan_timeout; }},
      {"stopped_speed", [](const SupervisorParams& p) { return p.stopped_speed; }},
      {"yaw_goal_tolerance", [](const SupervisorParams& p) { return p.yaw_goal_tolerance; }},
      {"wait_time", [](const SupervisorParams& p) { return p.wait_time; }},
      {"prediction_time", [](const SupervisorParams& p) { return p.prediction_time; }},
      {"drive_on_factor", [](const SupervisorParams& p) { return p.drive_on_factor; }},
      {"min_step_time", [](const SupervisorParams& p) { return p.min_step_time; }},
      {"escape_gain", [](const SupervisorParams& p) { return p.escape_gain; }},
      {"imminent_time", [](const SupervisorParams& p) { return p.imminent_time; }},
      {"approach_time", [](const SupervisorParams& p) { return p.approach_time; }},
      {"point_scatter", [](const SupervisorParams& p) { return p.point_scatter; }},
      {"clearance_growth", [](const SupervisorParams& p) { return p.prediction.clearance_growth; }},
      {"wall_turn_distance", [](const SupervisorParams& p) { return p.prediction.wall_turn_distance; }},
      {"walker_half_width", [](const SupervisorParams& p) { return p.prediction.walker_half_width; }},
      {"walker_outline", [](const SupervisorParams& p) { return p.prediction.walker_outline; }},
      {"walking_speed", [](const SupervisorParams& p) { return p.prediction.walking_speed; }},
      {"crossing_cell", [](const SupervisorParams& p) { return p.crossing.cell; }},
      {"crossing_memory", [](const SupervisorParams& p) { return p.crossing.memory; }},
      {"crossing_along_path_cosine", [](const SupervisorParams& p) { return p.crossing.along_path_cosine; }},
  };
  return table;
}

std::string refusal(const std::string& key, const std::string& value) {
  try {
    SupervisorParams::from(MapParameterSource(std::map<std::string, std::string>{{key, value}}));
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

Path line(Point2 a, Point2 b) {
  Path p;
  p.addSegment(a, b);
  return p;
}

MovingPoint walking(const Point2& at, const Point2& velocity) {
  MovingPoint m;
  m.position = at;
  m.velocity = velocity;
  return m;
}

}  // namespace

TEST(SupervisorParams, EveryNameFromReadsIsKnownHere) {
  const KeyRecorder recorder;
  SupervisorParams::from(recorder);
  for (const std::string& key : recorder.keys) EXPECT_EQ(fields().count(key), 1u) << key << " is read but not tested";
  for (const auto& [key, field] : fields()) EXPECT_EQ(recorder.keys.count(key), 1u) << key << " is not read";
}

TEST(SupervisorParams, EachNameSetsItsOwnFieldAndNoOther) {
  const SupervisorParams defaults;
  for (const auto& [key, field] : fields()) {
    if (key == "goal_tolerance") continue;               // the older name, overridden by xy_goal_tolerance's default
    const double value = field(defaults) * 0.5 + 0.013;  // valid for every one of them, and not the default
    ASSERT_NE(value, field(defaults)) << key;
    const MapParameterSource source(std::map<std::string, std::string>{{key, std::to_string(value)}});
    const SupervisorParams p = SupervisorParams::from(source);
    EXPECT_NEAR(field(p), value, 1e-9) << key;
    for (const auto& [other, other_field] : fields()) {
      if (other == key || (key == "xy_goal_tolerance" && other == "goal_tolerance")) continue;
      EXPECT_EQ(other_field(p), other_field(defaults)) << key << " also set " << other;
    }
  }
}

TEST(SupervisorParams, DefaultsAreTheValuesOfTheYaml) {
  const YAML::Node yaml = YAML::LoadFile(std::string(DPN_SOURCE_DIR) + "/config/avoidance.yaml");
  const SupervisorParams defaults;
  std::set<std::string> compared;
  for (const auto& entry : yaml) {
    const std::string key = entry.first.as<std::string>();
    const auto field = fields().find(key);
    if (field == fields().end()) continue;  // the nodelet's own (rate, obstacle_timeout, ...)
    compared.insert(key);
    EXPECT_EQ(entry.second.as<double>(), field->second(defaults)) << key << " differs between the yaml and the struct";
  }
  // Every tuned value is in the yaml, with its reason; the follower's numerics (sample_spacing, search_window),
  // stopped_speed and the older goal_tolerance name are not.
  const std::set<std::string> not_in_yaml = {"sample_spacing", "search_window", "stopped_speed", "goal_tolerance"};
  for (const auto& [key, field] : fields()) {
    if (not_in_yaml.count(key) == 0) {
      EXPECT_EQ(compared.count(key), 1u) << key << " is missing from config/avoidance.yaml";
    }
  }
}

TEST(SupervisorParams, EachBadValueIsRefusedNamingItsParameter) {
  for (const auto& [key, field] : fields()) {
    for (const char* bad : {"-1", "nan", "inf"}) {
      const std::string why = refusal(key, bad);
      // goal_tolerance is refused under its current name, xy_goal_tolerance.
      EXPECT_NE(why.find(key == "goal_tolerance" ? "xy_goal_tolerance" : key), std::string::npos)
          << key << "=" << bad << ": '" << why << "'";
    }
  }
  EXPECT_NE(refusal("crossing_cell", "0").find("crossing_cell"), std::string::npos);
  EXPECT_NE(refusal("crossing_along_path_cosine", "1.5").find("crossing_along_path_cosine"), std::string::npos);
  for (const char* zero_is_fine : {"drive_on_factor", "min_step_time", "escape_gain", "imminent_time", "approach_time",
                                   "point_scatter", "clearance_growth", "walking_speed"})
    EXPECT_EQ(refusal(zero_is_fine, "0"), "") << zero_is_fine;
  SupervisorParams bad;
  bad.prediction.walker_outline = -0.1;
  EXPECT_THROW(AvoidanceSupervisor{bad}, ParameterError);
  AvoidanceSupervisor sup;
  bad = {};
  bad.crossing.memory = -1.0;
  EXPECT_THROW(sup.setParams(bad), ParameterError);
  EXPECT_EQ(sup.params().crossing.memory, SupervisorParams{}.crossing.memory);
}

TEST(SupervisorParams, DriveOnTimeIsTheFactorTimesThePredictionTime) {
  SupervisorParams p;
  EXPECT_DOUBLE_EQ(AvoidanceSupervisor(p).driveOnTime(), 2.0 * p.prediction_time);  // as it always was
  p.drive_on_factor = 1.5;
  p.prediction_time = 4.0;
  AvoidanceSupervisor sup(p);
  EXPECT_DOUBLE_EQ(sup.driveOnTime(), 6.0);
  p.prediction_time = 2.0;  // live: the drive follows the prediction
  sup.setParams(p);
  EXPECT_DOUBLE_EQ(sup.driveOnTime(), 3.0);
}

TEST(SupervisorParams, PointScatterNarrowsTheCheckOfATightPath) {
  SupervisorParams p;
  p.margin = 0.05;
  AvoidanceSupervisor sup(p);
  sup.setPath(line({0, 0}, {3, 0}), 0.29);
  EXPECT_NEAR(sup.checkRadius(), 0.27, 1e-12);
  p.point_scatter = 0.0;
  sup.setParams(p);
  EXPECT_NEAR(sup.checkRadius(), 0.29, 1e-12);
  p.point_scatter = 0.1;
  sup.setParams(p);
  EXPECT_NEAR(sup.checkRadius(), p.robot_radius, 1e-12);  // never below the robot
}

TEST(PredictionParams, TheWalkersTurnWhereTheSettingsSay) {
  const Point2 at(0, 0), east(1, 0);
  const Points2 wall{Point2(2.0, 0.0)};
  PredictionParams p;
  EXPECT_NEAR(turnDistance(at, east, wall, 10.0, p), 2.0 - 0.75, 1e-12);
  p.wall_turn_distance = 0.5;
  EXPECT_NEAR(turnDistance(at, east, wall, 10.0, p), 1.5, 1e-12);
  // Beside their line: in their way only within walker_half_width.
  p = {};
  const Points2 beside{Point2(2.0, 0.4)};
  EXPECT_TRUE(std::isinf(turnDistance(at, east, beside, 10.0, p)));
  p.walker_half_width = 0.5;
  EXPECT_NEAR(turnDistance(at, east, beside, 10.0, p), 1.25, 1e-12);
  // Right in front of the point seen: their own outline, unless walker_outline is shorter.
  p = {};
  const Points2 own{Point2(0.2, 0.0)};
  EXPECT_TRUE(std::isinf(turnDistance(at, east, own, 10.0, p)));
  p.walker_outline = 0.1;
  EXPECT_EQ(turnDistance(at, east, own, 10.0, p), 0.0);
}

TEST(PredictionParams, ClearanceGrowthAndWalkingSpeedDecideWhereTheRobotMayStand) {
  const SampledPath track(line({0, 0}, {3, 0}), 0.02);
  const FollowerParams limits;
  // Someone walking past 1 m beside the standing robot: clear at 0.1 m of growth per second, not at 0.3.
  const MovingPoints passing{walking({0.5, 1.0}, {1.0, 0.0})};
  PredictionParams p;
  EXPECT_TRUE(predictPlan(track, 0.5, 0.0, 0.0, limits, passing, 0.3, 3.0, {}, p).clear());
  p.clearance_growth = 0.3;
  EXPECT_FALSE(predictPlan(track, 0.5, 0.0, 0.0, limits, passing, 0.3, 3.0, {}, p).clear());
  // Someone measured slow, heading for the robot: their lane is taken at walking_speed.
  const MovingPoints slow{walking({0.5, 2.0}, {0.0, -0.1})};
  p = {};
  EXPECT_FALSE(predictPlan(track, 0.5, 0.0, 0.0, limits, slow, 0.3, 3.0, {}, p).clear());
  p.walking_speed = 0.0;
  EXPECT_TRUE(predictPlan(track, 0.5, 0.0, 0.0, limits, slow, 0.3, 3.0, {}, p).clear());
}

TEST(AvoidanceSupervisor, RemembersWhereSomeoneCrossedForCrossingMemory) {
  SupervisorParams p;
  p.crossing.memory = 1.0;
  AvoidanceSupervisor sup(p);
  sup.setPath(line({0, 0}, {5, 0}));
  PlanarPose pose;
  // Someone crossing 3 m ahead (outside check_distance), and someone walking along the path.
  sup.setObstacles({Point2(3.0, 1.0), Point2(4.0, 0.0)}, {Point2(0.0, -1.0), Point2(-1.0, 0.0)});
  sup.update(pose, 0.0);
  ASSERT_EQ(sup.crossings().points().size(), 1u);
  EXPECT_NEAR((sup.crossings().points()[0] - Point2(3.0, 1.0)).norm(), 0.0, 1e-12);
  sup.setObstacles({});
  sup.update(pose, 0.9);
  EXPECT_EQ(sup.crossings().points().size(), 1u);
  sup.update(pose, 1.1);
  EXPECT_TRUE(sup.crossings().points().empty());
}

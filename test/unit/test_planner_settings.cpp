// PlannerSettings: the one way the Planner nodelet and `dpn plan` read the request settings.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "depth_polygon_nav/planning/planner_settings.hpp"

using namespace depth_polygon_nav;

namespace {

std::string refusal(const std::string& key, const std::string& value) {
  try {
    PlannerSettings::from(MapParameterSource(std::map<std::string, std::string>{{key, value}}));
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerSettings, MissingKeysKeepTheDefaultsAndGivenOnesAreRead) {
  const PlannerSettings defaults = PlannerSettings::from(NoParameters());
  EXPECT_DOUBLE_EQ(defaults.robot_radius, 0.2);
  EXPECT_DOUBLE_EQ(defaults.safety_radius, 0.0);
  EXPECT_DOUBLE_EQ(defaults.time_budget, 1.0);
  EXPECT_DOUBLE_EQ(defaults.path_spacing, 0.05);
  const PlannerSettings s = PlannerSettings::from(MapParameterSource(
      {{"robot_radius", "0.3"}, {"safety_radius", "0.5"}, {"time_budget", "2.5"}, {"path_spacing", "0.1"}}));
  EXPECT_DOUBLE_EQ(s.robot_radius, 0.3);
  EXPECT_DOUBLE_EQ(s.safety_radius, 0.5);
  EXPECT_DOUBLE_EQ(s.time_budget, 2.5);
  EXPECT_DOUBLE_EQ(s.path_spacing, 0.1);
  // A zero robot radius plans a point robot: allowed.
  EXPECT_EQ(refusal("robot_radius", "0"), "");
}

TEST(PlannerSettings, EachBadValueIsRefusedNamingItsParameter) {
  const std::pair<const char*, const char*> bad[] = {
      {"robot_radius", "-0.1"}, {"robot_radius", "nan"},   {"robot_radius", "inf"},
      {"safety_radius", "-1"},  {"time_budget", "0"},      {"time_budget", "-2"},
      {"path_spacing", "0"},    {"path_spacing", "-0.05"}, {"robot_radius", "wide"}};
  for (const auto& [key, value] : bad) {
    const std::string why = refusal(key, value);
    EXPECT_NE(why.find(key), std::string::npos) << key << "=" << value << ": '" << why << "'";
  }
}

TEST(PlannerSettings, ApplyToFillsTheRequest) {
  PlannerSettings s;
  s.robot_radius = 0.35;
  s.safety_radius = 0.6;
  s.time_budget = 0.25;
  PlanRequest req;
  s.applyTo(req);
  EXPECT_DOUBLE_EQ(req.radius, 0.35);
  EXPECT_DOUBLE_EQ(req.safety_radius, 0.6);
  EXPECT_DOUBLE_EQ(req.time_budget, 0.25);
}

TEST(PlannerSettings, PaddingIsPlannedBeyondTheRobotRadius) {
  PlannerSettings s;
  s.robot_radius = 0.25;
  s.padding = 0.03;
  PlanRequest req;
  s.applyTo(req);
  EXPECT_DOUBLE_EQ(req.radius, 0.28);
  EXPECT_NE(refusal("padding", "-0.1").find("padding"), std::string::npos);
}

}  // namespace

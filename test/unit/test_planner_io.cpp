// Planner messages and files: line/arc path messages, sampled nav_msgs/Path, markers, path/scenario JSON,
// and the dpn plan / benchmark-planners commands end to end.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/path_json.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"

using namespace depth_polygon_nav;
namespace fs = std::filesystem;

namespace {

std::string g_bin_dir;  // where dpn lives: next to this test

Path sample() {
  Path p;
  p.addSegment(Point2(0, 0), Point2(1, -0.2));
  p.addArc(Arc{Point2(1, 0), 0.2, Point2(1, -0.2), Point2(1.2, 0), true});
  p.addSegment(Point2(1.2, 0), Point2(-3.5, 2));
  return p;
}

int run(const std::string& args) {
  const int rc = std::system((g_bin_dir + "/dpn " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(PlannerConversions, LineArcMessageRoundTrip) {
  std_msgs::Header h;
  h.frame_id = "world";
  const Path p = sample();
  const LineArcPath msg = ros_conv::toMsg(p, h, p.length(), 0.2);
  ASSERT_EQ(msg.pieces.size(), 3u);
  EXPECT_EQ(msg.pieces[1].type, LineArcPiece::ARC);
  EXPECT_TRUE(msg.pieces[1].ccw);
  const Path back = ros_conv::fromMsg(msg);
  EXPECT_NEAR(back.length(), p.length(), 1e-12);
  LineArcPath bad = msg;
  bad.pieces[0].type = 7;
  EXPECT_THROW(ros_conv::fromMsg(bad), InputError);
}

TEST(PlannerConversions, NavPathIsSampledAndHeadsAlongThePath) {
  std_msgs::Header h;
  h.frame_id = "world";
  const nav_msgs::Path nav = ros_conv::toNavPath(sample(), h, 0.05);
  ASSERT_GT(nav.poses.size(), 10u);
  EXPECT_EQ(nav.header.frame_id, "world");
  for (size_t i = 1; i < nav.poses.size(); ++i) {
    const auto &a = nav.poses[i - 1].pose, &b = nav.poses[i].pose;
    EXPECT_LE(std::hypot(b.position.x - a.position.x, b.position.y - a.position.y), 0.05 + 1e-9);
  }
  const auto& first = nav.poses.front().pose.orientation;
  EXPECT_NEAR(2.0 * std::atan2(first.z, first.w), std::atan2(-0.2, 1.0), 1e-9);
  EXPECT_TRUE(ros_conv::toNavPath(Path(), h, 0.05).poses.empty());
}

TEST(PlannerConversions, MarkersShowCirclesAndPath) {
  PlanResult r;
  r.path = sample();
  r.circles = {{Point2(1, 0), 0.2}};
  std_msgs::Header h;
  const auto arr = ros_conv::plannerMarkers(r, h, 0.05);
  ASSERT_EQ(arr.markers.size(), 3u);  // DELETEALL, circles, path
  EXPECT_EQ(arr.markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(arr.markers[1].ns, "grown_circles");
  EXPECT_EQ(arr.markers[2].ns, "path");
}

TEST(PathJson, RoundTripAndErrors) {
  const Path p = sample();
  const nlohmann::json j = nlohmann::json::parse(io::pathToJson(p).dump());
  EXPECT_EQ(j[0]["type"], "line");
  EXPECT_EQ(j[1]["type"], "arc");
  EXPECT_EQ(j[2]["to"][0], -3.5);
  EXPECT_NEAR(io::pathFromJson(j).length(), p.length(), 1e-12);
  nlohmann::json bad = j;
  bad[1].erase("ccw");
  EXPECT_THROW(io::pathFromJson(bad), io::FileError);
  bad = j;
  bad[0]["type"] = "spline";
  EXPECT_THROW(io::pathFromJson(bad), io::FileError);
}

TEST(ScenarioJson, ShippedScenariosParse) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("data/planning")) {
    const auto s = io::scenarioFromJson(io::readJson(e.path().string()), e.path().string());
    EXPECT_FALSE(s.request.polygons.empty()) << e.path();
    EXPECT_GT(s.request.radius, 0.0) << e.path();
    ++n;
  }
  EXPECT_GE(n, 5);
  EXPECT_THROW(io::scenarioFromJson(nlohmann::json{{"polygons", nlohmann::json::array()}}, "x"), io::FileError);
}

TEST(DpnPlan, WritesACheckedPathAndStatuses) {
  const std::string out = (fs::temp_directory_path() / "dpn_plan_test.json").string();
  ASSERT_EQ(run("plan --polygons data/planning/two_boxes.json --start -0.5,0 --goal 5,0.3 --radius 0.2 --out " + out),
            0);
  const auto j = io::readJson(out);
  EXPECT_EQ(j["status"], "ok");
  const Path p = io::pathFromJson(j["segments"]);
  EXPECT_NEAR(j["length"].get<double>(), p.length(), 1e-9);
  const auto world = io::polygonsFromJson(io::readJson("data/planning/two_boxes.json"));
  const auto rep = PathChecker(world).check(p, Point2(-0.5, 0), Point2(5, 0.3), 0.2);
  EXPECT_TRUE(rep.valid) << rep.problem;
  EXPECT_NEAR(j["min_clearance"].get<double>(), rep.clearance, 1e-9);
  EXPECT_TRUE(j.contains("time_ms"));

  // Start inside a box: the file says so, exit status 3.
  ASSERT_EQ(run("plan --polygons data/planning/two_boxes.json --start 1.5,0 --goal 5,0.3 --radius 0.2 --out " + out),
            3);
  EXPECT_EQ(io::readJson(out)["status"], "start_in_collision");
  // Usage errors: exit status 2.
  EXPECT_EQ(run("plan --polygons data/planning/two_boxes.json --start 1.5 --goal 5,0.3 --radius 0.2 --out " + out), 2);
  EXPECT_EQ(run("plan --polygons data/planning/two_boxes.json --start 0,0 --goal 5,0.3 --out " + out), 2);
  EXPECT_EQ(
      run("plan --polygons data/planning/two_boxes.json --start 0,0 --goal 5,0.3 --radius 0.2 --colour red --out " +
          out),
      2);
  // Settings PlannerSettings refuses, as in the nodelet: usage errors too.
  EXPECT_EQ(run("plan --polygons data/planning/two_boxes.json --start 0,0 --goal 5,0.3 --radius -0.1 --out " + out), 2);
  EXPECT_EQ(run("plan --polygons data/planning/two_boxes.json --start 0,0 --goal 5,0.3 --radius 0.2 --time-budget 0 "
                "--out " +
                out),
            2);
  EXPECT_EQ(run("plan --polygons data/planning/two_boxes.json --start 0,0 --goal 5,0.3 --radius 0.2 --safety -1 "
                "--out " +
                out),
            2);
  // Another planner by name.
  EXPECT_EQ(run("plan --polygons data/planning/two_boxes.json --start -0.5,0 --goal 5,0.3 --radius 0.2 "
                "--planner depth_polygon_nav/GridAStarPlanner --resolution 0.05 --out " +
                out),
            0);
  EXPECT_EQ(run("plan --polygons data/planning/two_boxes.json --start -0.5,0 --goal 5,0.3 --radius 0.2 "
                "--planner depth_polygon_nav/Nope --out " +
                out),
            1);
}

TEST(DpnBenchmarkPlanners, WritesJsonAndCsv) {
  const std::string prefix = (fs::temp_directory_path() / "dpn_bench_test" / "report").string();
  ASSERT_EQ(run("benchmark-planners --scenarios data/planning --planners ours,grid_astar --repeat 1 --no-plot --out " +
                prefix),
            0);
  const auto j = io::readJson(prefix + ".json");
  ASSERT_TRUE(j["results"].is_array());
  int ours_ok = 0;
  for (const auto& row : j["results"]) ours_ok += row["planner"] == "ours" && row["success"].get<bool>();
  EXPECT_GE(ours_ok, 5);
  std::ifstream csv(prefix + ".csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "scenario,planner,status,success,length,time_ms,clearance,vertices,pieces");
  EXPECT_EQ(run("benchmark-planners --scenarios random:0 --out " + prefix), 2);
}

TEST(DpnBenchmarkPlanners, FurnishedRoomsAreScenariosToo) {
  const std::string prefix = (fs::temp_directory_path() / "dpn_bench_test" / "rooms").string();
  ASSERT_EQ(
      run("benchmark-planners --scenarios rooms:2 --rooms 2 --planners ours --repeat 1 --no-plot --out " + prefix), 0);
  const auto j = io::readJson(prefix + ".json");
  ASSERT_EQ(j["results"].size(), 2u);
  for (const auto& row : j["results"]) EXPECT_TRUE(row["success"].get<bool>()) << row.dump();
  EXPECT_EQ(run("benchmark-planners --scenarios rooms:0 --out " + prefix), 2);
  EXPECT_EQ(run("benchmark-planners --scenarios rooms:1 --rooms 0 --out " + prefix), 2);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  g_bin_dir = fs::absolute(fs::path(argv[0])).parent_path().string();
  return RUN_ALL_TESTS();
}

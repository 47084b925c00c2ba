// The ROS-free rule, enforced: no file of the core, io or sim libraries includes a ROS, nodelet, pluginlib
// or message header, and the core does not include the simulator. CMake cannot enforce it (Debian's ROS
// headers are in /usr/include, which every target sees), so this test reads the sources.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kCoreStages{"common",  "perception", "world",    "clustering", "hull",
                                           "polygon", "planning",   "tracking", "avoidance",  "grid"};

// Header prefixes that belong to ROS (or need it): roscpp, nodelet, pluginlib, tf, messages, transports.
const std::regex kRosHeader(
    R"((ros|nodelet|pluginlib|class_loader|tf|tf2|tf2_ros|tf2_msgs|tf2_eigen|tf2_geometry_msgs|actionlib|)"
    R"(actionlib_msgs|std_msgs|std_srvs|geometry_msgs|sensor_msgs|nav_msgs|visualization_msgs|diagnostic_msgs|)"
    R"(diagnostic_updater|dynamic_reconfigure|image_transport|cv_bridge|message_filters|rosbag|rosgraph_msgs|)"
    R"(laser_geometry|pcl_conversions|pcl_ros|image_geometry|move_base_msgs|depth_image_proc)/.*)");
// Our own ROS-side headers and generated messages/configs (depth_polygon_nav/Foo.h, FooConfig.h).
const std::regex kOwnRosHeader(R"(depth_polygon_nav/(ros|sim_ros|nodelets)/.*|depth_polygon_nav/[A-Z]\w*\.h)");
const std::regex kSimHeader(R"(depth_polygon_nav/sim/.*)");
const std::regex kInclude(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");

struct Violation {
  std::string file, header;
};

std::vector<Violation> scan(const fs::path& dir, bool forbid_sim) {
  std::vector<Violation> out;
  if (!fs::exists(dir)) return out;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const auto ext = entry.path().extension();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    std::ifstream in(entry.path());
    std::string line;
    std::smatch m;
    while (std::getline(in, line)) {
      if (!std::regex_search(line, m, kInclude)) continue;
      const std::string h = m[1];
      if (std::regex_match(h, kRosHeader) || std::regex_match(h, kOwnRosHeader) ||
          (forbid_sim && std::regex_match(h, kSimHeader)))
        out.push_back({entry.path().string(), h});
    }
  }
  return out;
}

std::string describe(const std::vector<Violation>& v) {
  std::string s;
  for (const auto& x : v) s += "  " + x.file + " includes " + x.header + "\n";
  return s;
}

}  // namespace

TEST(RosFreeCore, RuleRecognisesRosHeaders) {
  for (const char* h : {"ros/ros.h", "sensor_msgs/Image.h", "pluginlib/class_list_macros.hpp", "tf2_ros/buffer.h",
                        "nodelet/nodelet.h", "depth_polygon_nav/ros/conversions.hpp", "depth_polygon_nav/LineArcPath.h",
                        "depth_polygon_nav/PlannerConfig.h"})
    EXPECT_TRUE(std::regex_match(std::string(h), kRosHeader) || std::regex_match(std::string(h), kOwnRosHeader)) << h;
  for (const char* h : {"Eigen/Core", "opencv2/core.hpp", "pcl/point_types.h", "CGAL/convex_hull_2.h",
                        "ompl/base/SpaceInformation.h", "depth_polygon_nav/common/geometry.hpp"})
    EXPECT_FALSE(std::regex_match(std::string(h), kRosHeader) || std::regex_match(std::string(h), kOwnRosHeader)) << h;
}

TEST(RosFreeCore, CoreStagesIncludeNoRosAndNoSimulator) {
  const fs::path root(DPN_SOURCE_DIR);
  std::vector<Violation> all;
  size_t dirs = 0;
  for (const auto& stage : kCoreStages) {
    for (const fs::path& dir : {root / "include/depth_polygon_nav" / stage, root / "src" / stage}) {
      dirs += fs::exists(dir) ? 1 : 0;
      const auto v = scan(dir, /*forbid_sim=*/true);
      all.insert(all.end(), v.begin(), v.end());
    }
  }
  EXPECT_EQ(dirs, 2 * kCoreStages.size()) << "every stage has include/ and src/ folders";
  EXPECT_TRUE(all.empty()) << describe(all);
}

TEST(RosFreeCore, IoAndSimIncludeNoRos) {
  const fs::path root(DPN_SOURCE_DIR);
  std::vector<Violation> all;
  for (const char* lib : {"io", "sim"}) {
    for (const fs::path& dir : {root / "include/depth_polygon_nav" / lib, root / "src" / lib}) {
      ASSERT_TRUE(fs::exists(dir)) << dir;
      const auto v = scan(dir, /*forbid_sim=*/false);
      all.insert(all.end(), v.begin(), v.end());
    }
  }
  EXPECT_TRUE(all.empty()) << describe(all);
}

TEST(RosFreeCore, HeadersMirrorSources) {
  // A stage source whose name has no header of the same name in the same stage is allowed (a strategy's
  // heavy template unit), but every stage header folder has a source folder and the reverse.
  const fs::path root(DPN_SOURCE_DIR);
  for (const auto& stage : kCoreStages) {
    EXPECT_TRUE(fs::is_directory(root / "include/depth_polygon_nav" / stage)) << stage;
    EXPECT_TRUE(fs::is_directory(root / "src" / stage)) << stage;
  }
  for (const char* gone : {"core", "strategies", "tools"})
    EXPECT_FALSE(fs::exists(root / "include/depth_polygon_nav" / gone)) << gone << " is not a stage";
}

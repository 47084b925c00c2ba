// `dpn project` end to end: a depth image and camera info written to disk, the real binary run on them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "run_command.hpp"

using namespace depth_polygon_nav;
namespace fs = std::filesystem;

class CliProject : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpn_cli_project_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    camera_ = CameraModel::kinect();
    io::writeCameraInfoYaml(path("camera.yaml"), camera_);
    // A wall 2 m in front of a level camera, in millimetres.
    cv::imwrite(path("wall.png"), cv::Mat(camera_.height, camera_.width, CV_16UC1, cv::Scalar(2000)));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  tools::CommandOutput dpn(const std::string& args) const {
    return tools::runCommand(std::string(DPN_TOOL) + " " + args);
  }

  fs::path dir_;
  CameraModel camera_;
};

TEST_F(CliProject, ProjectsAWall) {
  const auto r = dpn("project --depth " + path("wall.png") + " --camera-info " + path("camera.yaml") +
                     " --camera-pose 1,-0.5,1,0,0,1.5707963267948966 --h-min 0.2 --h-max 1.2 --out " + path("p.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = io::readJson(path("p.json"));
  EXPECT_EQ(j.at("frame"), "world");
  EXPECT_EQ(j.at("counts").at("pixels"), 640 * 480);
  EXPECT_EQ(j.at("counts").at("valid"), 640 * 480);
  const Points2 pts = io::pointsFromJson(j);
  EXPECT_EQ(pts.size(), j.at("counts").at("in_band").get<size_t>());
  ASSERT_GT(pts.size(), 100000u);
  // Facing +y from (1, -0.5): the wall is the line y = 1.5.
  for (const auto& p : pts) ASSERT_NEAR(p.y(), 1.5, 1e-4);
  EXPECT_GE(j.at("time_ms").get<double>(), 0.0);
  EXPECT_GT(j.at("footprint").size(), 4u);
}

TEST_F(CliProject, BadInputExitsNonZeroWithOneLine) {
  const std::string base = "project --depth " + path("wall.png") + " --camera-info " + path("camera.yaml");
  struct Case {
    std::string args, expect;
  } cases[] = {
      {base + " --out " + path("o.json"), "--camera-pose is required"},
      {base + " --camera-pose 1,2,3 --out " + path("o.json"), "expected 6"},
      {base + " --camera-pose 0,0,1,0,0,0", "--out is required"},
      {base + " --camera-pose 0,0,1,0,0,nan --out " + path("o.json"), "not a finite number"},
      {base + " --camera-pose 0,0,1,0,0,0 --h-min 2 --h-max 1 --out " + path("o.json"), "h_min < h_max"},
      {base + " --camera-pose 0,0,1,0,0,0 --bogus 1 --out " + path("o.json"), "unknown option --bogus"},
      {"project --depth " + path("missing.png") + " --camera-info " + path("camera.yaml") +
           " --camera-pose 0,0,1,0,0,0 --out " + path("o.json"),
       "cannot read image"},
  };
  for (const auto& c : cases) {
    const auto r = dpn(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << " -> " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  EXPECT_FALSE(fs::exists(path("o.json")));
}

TEST_F(CliProject, ZeroFocalLengthCameraInfoIsNamed) {
  CameraModel bad = camera_;
  bad.fx = 0;
  // writeCameraInfoYaml does not validate, so a broken calibration file can be made.
  io::writeCameraInfoYaml(path("bad.yaml"), bad);
  const auto r = dpn("project --depth " + path("wall.png") + " --camera-info " + path("bad.yaml") +
                     " --camera-pose 0,0,1,0,0,0 --out " + path("o.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("focal length"), std::string::npos) << r.output;
}

TEST_F(CliProject, HelpListsTheOptions) {
  const auto r = dpn("project --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--camera-pose"), std::string::npos);
  const auto top = dpn("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.output.find("project"), std::string::npos);
  EXPECT_NE(dpn("no-such-command").exit_code, 0);
}

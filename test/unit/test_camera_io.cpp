// The camera_info YAML reader: a good file gives the model, every malformed one a FileError (found by
// fuzz_camera_yaml: valid YAML of the wrong shape used to escape as a yaml-cpp exception).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/io/json_io.hpp"

using namespace depth_polygon_nav;

namespace {

const char* kGood =
    "image_width: 64\nimage_height: 48\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
    "  data: [50, 0, 31.5, 0, 50, 23.5, 0, 0, 1]\ndistortion_model: plumb_bob\n"
    "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [0, 0, 0, 0, 0]\n";

std::string writeYaml(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(CameraInfoYaml, ReadsAGoodFile) {
  const CameraModel c = io::readCameraInfoYaml(writeYaml("good", kGood));
  EXPECT_EQ(c.width, 64);
  EXPECT_EQ(c.height, 48);
  EXPECT_DOUBLE_EQ(c.fx, 50.0);
  EXPECT_DOUBLE_EQ(c.cy, 23.5);
  EXPECT_EQ(c.D.size(), 5u);
}

TEST(CameraInfoYaml, WrongShapesAreFileErrors) {
  const std::string good = kGood;
  const std::string shapes[] = {
      // The fuzzer's find: a scalar where camera_matrix's map belongs.
      "image_width: 64\nimage_height: 48\ncamera_matrix: row\n",
      "- a list\n- at the top\n",
      "just a scalar\n",
      good.substr(0, good.find("distortion_model")) + "distortion_model: {a: map}\n",
      "image_width: 64\nimage_height: 48\ncamera_matrix:\n  data: {not: a list}\n",
  };
  int i = 0;
  for (const std::string& text : shapes) {
    const std::string path = writeYaml("shape" + std::to_string(i++), text);
    try {
      io::readCameraInfoYaml(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const io::FileError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a FileError for '" << text << "': " << e.what();
    }
  }
}

// dpn project-bag over compressedDepth bags: the recorded Kinect frame stored raw and as compressedDepth (PNG
// under both format strings, RVL) must give the same /obstacle_points, byte for byte; a corrupt message is
// counted as invalid, not fatal; --depth-transport picks the topic.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "depth_polygon_nav/common/pose.hpp"
#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/perception/compressed_depth.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/sim_ros/sim_messages.hpp"
#include "run_command.hpp"

using namespace depth_polygon_nav;
namespace fs = std::filesystem;

namespace {

const char* kRawTopic = "/camera/depth/image_raw";
const char* kCompressedTopic = "/camera/depth/image_raw/compressedDepth";
const char* kInfoTopic = "/camera/depth/camera_info";
const char* kFrame = "test_camera";

class ProjectBagCompressed : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpn_project_bag_cd_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    depth_ = io::readDepthImage("data/kinect_frame/depth.png");
    ASSERT_EQ(depth_.type(), CV_16UC1);
    camera_ = io::readCameraInfoYaml("data/kinect_frame/camera_info.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The frame's pose (camera_pose.txt: the camera body's x y z roll pitch yaw in the world) and its info.
  void writeCommon(rosbag::Bag& bag, int frames) const {
    const Eigen::Isometry3d pose = poseFromXyzRpy(0.213205, 0.030153, 1.438124, -0.038397, 0.575959, 0.314159) *
                                   RobotGeometry::cameraLinkToOptical();
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(ros_conv::toTransformMsg(pose, "odom", kFrame, ros::Time(1)));
    bag.write("/tf_static", ros::Time(1), tf);
    for (int i = 1; i <= frames; ++i)
      bag.write(kInfoTopic, ros::Time(i), ros_conv::toCameraInfo(camera_, kFrame, ros::Time(i)));
  }

  sensor_msgs::Image rawFrame(int i) const {
    sensor_msgs::Image img;
    img.header.stamp = ros::Time(i);
    img.header.frame_id = kFrame;
    img.encoding = "16UC1";
    img.width = depth_.cols;
    img.height = depth_.rows;
    img.step = depth_.cols * 2;
    img.data.assign(depth_.data, depth_.data + depth_.total() * 2);
    return img;
  }

  sensor_msgs::CompressedImage compressedFrame(int i, const std::string& format, std::vector<uint8_t> data) const {
    sensor_msgs::CompressedImage msg;
    msg.header.stamp = ros::Time(i);
    msg.header.frame_id = kFrame;
    msg.format = format;
    msg.data = std::move(data);
    return msg;
  }

  // The reference layout by hand: a zeroed 12-byte header, then the PNG.
  std::vector<uint8_t> pngMessage() const {
    std::vector<uint8_t> data(12, 0), png;
    EXPECT_TRUE(cv::imencode(".png", depth_, png));
    data.insert(data.end(), png.begin(), png.end());
    return data;
  }

  std::map<ros::Time, sensor_msgs::PointCloud2::ConstPtr> clouds(const std::string& bag_path) const {
    std::map<ros::Time, sensor_msgs::PointCloud2::ConstPtr> out;
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/obstacle_points")))
      if (auto c = m.instantiate<sensor_msgs::PointCloud2>()) out[c->header.stamp] = c;
    return out;
  }

  tools::CommandOutput projectBag(const std::string& in, const std::string& out, const std::string& extra = "") {
    return tools::runCommand(std::string(DPN_TOOL) + " project-bag --bag " + path(in) + " --out " + path(out) + " " +
                             extra);
  }

  fs::path dir_;
  cv::Mat depth_;
  CameraModel camera_;
};

}  // namespace

TEST_F(ProjectBagCompressed, CompressedFramesProjectLikeRawOnes) {
  {
    rosbag::Bag raw(path("raw.bag"), rosbag::bagmode::Write);
    writeCommon(raw, 3);
    for (int i = 1; i <= 3; ++i) raw.write(kRawTopic, ros::Time(i), rawFrame(i));
  }
  {
    rosbag::Bag cd(path("cd.bag"), rosbag::bagmode::Write);
    writeCommon(cd, 4);
    cd.write(kCompressedTopic, ros::Time(1), compressedFrame(1, "16UC1; compressedDepth png", pngMessage()));
    cd.write(kCompressedTopic, ros::Time(2), compressedFrame(2, "16UC1; compressedDepth", pngMessage()));
    CompressedDepthOptions rvl;
    rvl.compression = DepthCompression::kRvl;
    DepthView view = io::depthView(depth_);
    const CompressedDepth encoded = encodeCompressedDepth(view, rvl);
    cd.write(kCompressedTopic, ros::Time(3), compressedFrame(3, encoded.format, encoded.data));
    std::vector<uint8_t> corrupt = pngMessage();
    corrupt.resize(corrupt.size() / 2);
    cd.write(kCompressedTopic, ros::Time(4), compressedFrame(4, "16UC1; compressedDepth png", corrupt));
  }
  const auto r_raw = projectBag("raw.bag", "raw_points.bag");
  ASSERT_EQ(r_raw.exit_code, 0) << r_raw.output;
  const auto r_cd = projectBag("cd.bag", "cd_points.bag");
  ASSERT_EQ(r_cd.exit_code, 0) << r_cd.output;
  EXPECT_NE(r_cd.output.find("projected 3 depth frames"), std::string::npos) << r_cd.output;
  EXPECT_NE(r_cd.output.find("1 invalid"), std::string::npos) << r_cd.output;

  const auto raw = clouds(path("raw_points.bag")), cd = clouds(path("cd_points.bag"));
  ASSERT_EQ(raw.size(), 3u);
  ASSERT_EQ(cd.size(), 3u);
  for (int i = 1; i <= 3; ++i) {
    SCOPED_TRACE(i);
    const auto& a = raw.at(ros::Time(i));
    const auto& b = cd.at(ros::Time(i));
    EXPECT_GT(a->width * a->height, 1000u);
    EXPECT_EQ(a->width, b->width);
    EXPECT_TRUE(a->data == b->data);
  }
}

TEST_F(ProjectBagCompressed, DepthTransportChoosesTheTopic) {
  {
    rosbag::Bag both(path("both.bag"), rosbag::bagmode::Write);
    writeCommon(both, 2);
    both.write(kRawTopic, ros::Time(1), rawFrame(1));
    both.write(kCompressedTopic, ros::Time(2), compressedFrame(2, "16UC1; compressedDepth png", pngMessage()));
  }
  auto stampsOf = [&](const std::string& extra) {
    const auto r = projectBag("both.bag", "out.bag", extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::vector<double> stamps;
    for (const auto& [t, c] : clouds(path("out.bag"))) stamps.push_back(t.toSec());
    return stamps;
  };
  EXPECT_EQ(stampsOf(""), std::vector<double>{1.0});  // auto: raw when the bag has it
  EXPECT_EQ(stampsOf("--depth-transport raw"), std::vector<double>{1.0});
  EXPECT_EQ(stampsOf("--depth-transport compressedDepth"), std::vector<double>{2.0});
  EXPECT_EQ(projectBag("both.bag", "out.bag", "--depth-transport jpeg").exit_code, 2);
}

TEST_F(ProjectBagCompressed, SimulatedCompressedDepthBagProjectsLikeTheRawOne) {
  const std::string sim = std::string(DPN_TOOL) +
                          " simulate --scene ../config/scenes/thesis_room.yaml"
                          " --script ../config/scripts/thesis_sweep.yaml --quiet --out ";
  ASSERT_EQ(tools::runCommand(sim + path("raw_sim.bag")).exit_code, 0);
  const auto r = tools::runCommand(sim + path("cd_sim.bag") + " --depth-format compressedDepth");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  {
    rosbag::Bag bag(path("cd_sim.bag"), rosbag::bagmode::Read);
    EXPECT_EQ(rosbag::View(bag, rosbag::TopicQuery(kRawTopic)).size(), 0u);
    EXPECT_GT(rosbag::View(bag, rosbag::TopicQuery(kCompressedTopic)).size(), 6u);
  }
  ASSERT_EQ(projectBag("raw_sim.bag", "raw_sim_points.bag", "--first 6").exit_code, 0);
  ASSERT_EQ(projectBag("cd_sim.bag", "cd_sim_points.bag", "--first 6").exit_code, 0);
  const auto raw = clouds(path("raw_sim_points.bag")), cd = clouds(path("cd_sim_points.bag"));
  ASSERT_EQ(raw.size(), 6u);
  ASSERT_EQ(cd.size(), 6u);
  size_t points = 0;
  for (const auto& [stamp, cloud] : raw) {
    ASSERT_TRUE(cd.count(stamp));
    EXPECT_TRUE(cloud->data == cd.at(stamp)->data) << stamp;
    points += cloud->width * cloud->height;
  }
  EXPECT_GT(points, 1000u);
  EXPECT_EQ(tools::runCommand(sim + path("x.bag") + " --depth-format jpeg").exit_code, 2);
}

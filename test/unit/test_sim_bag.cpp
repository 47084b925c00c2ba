// dpn simulate's bag writer: written, read back with the rosbag API, deterministic, and consistent with the
// frame and topic contract (stamps between poses, latched /tf_static, 16UC1 depth in the optical frame).
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/image_encodings.h>

#include <boost/filesystem.hpp>
#include <cmath>

#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "depth_polygon_nav/sim_ros/sim_bag.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;
using ros_conv::SimTopics;

namespace {
const char* kScript = R"(
name: short
start: {x: 0.5, y: 0.2, yaw_deg: 10}
head: {pan_deg: 30, tilt_deg: 25}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 4}
segments:
  - {duration: 1.0, pan_deg: -30}
  - {duration: 1.0, vx: 0.3, wz_deg: 15, snapshot: true}
)";

std::string tempBag(const std::string& name) {
  return (boost::filesystem::temp_directory_path() / ("dpn_test_sim_" + name + ".bag")).string();
}

std::vector<uint8_t> depthBytes(const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::vector<uint8_t> out;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery(SimTopics::kDepth))) {
    auto img = m.instantiate<sensor_msgs::Image>();
    out.insert(out.end(), img->data.begin(), img->data.end());
  }
  return out;
}
}  // namespace

class SimBag : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::Time::init();
    scene_ = io::loadScene("../config/scenes/thesis_room.yaml");
    script_ = io::scriptFromYamlText(kScript);
  }
  Scene scene_;
  Script script_;
};

namespace {

/// The stamps of the poses (odom -> base_footprint) and of the sensors' messages, in bag order.
struct BagStamps {
  std::vector<double> pose, sensor;
};

void expectTopicTypes(rosbag::View& all) {
  std::map<std::string, std::string> types;
  for (const auto* c : all.getConnections()) types[c->topic] = c->datatype;
  EXPECT_EQ(types[SimTopics::kTf], "tf2_msgs/TFMessage");
  EXPECT_EQ(types[SimTopics::kTfStatic], "tf2_msgs/TFMessage");
  EXPECT_EQ(types[SimTopics::kJointStates], "sensor_msgs/JointState");
  EXPECT_EQ(types[SimTopics::kDepth], "sensor_msgs/Image");
  EXPECT_EQ(types[SimTopics::kCameraInfo], "sensor_msgs/CameraInfo");
  EXPECT_EQ(types[SimTopics::kScan], "sensor_msgs/LaserScan");
}

void expectTf(const rosbag::MessageInstance& m, const tf2_msgs::TFMessage& tf, BagStamps& stamps) {
  if (m.getTopic() == SimTopics::kTf) {
    // REP-105: the localization's map -> odom, then the odometry's odom -> base_footprint.
    ASSERT_EQ(tf.transforms.size(), 2u);
    EXPECT_EQ(tf.transforms[0].header.frame_id, "map");
    EXPECT_EQ(tf.transforms[0].child_frame_id, "odom");
    const auto& t = tf.transforms[1];
    EXPECT_EQ(t.header.frame_id, "odom");
    EXPECT_EQ(t.child_frame_id, "base_footprint");
    EXPECT_EQ(t.transform.translation.z, 0.0);
    EXPECT_EQ(tf.transforms[0].header.stamp, t.header.stamp);
    stamps.pose.push_back(t.header.stamp.toSec());
  } else {
    ASSERT_EQ(tf.transforms.size(), 1u);
    const auto& t = tf.transforms[0];
    EXPECT_EQ(t.header.frame_id, "base_link");
    EXPECT_EQ(t.child_frame_id, "laser");
    EXPECT_NEAR(t.transform.translation.z + 0.24, 0.3, 1e-12);  // the scan plane above the floor
    EXPECT_EQ(m.getConnectionHeader()->at("latching"), "1");
  }
}

void expectDepth(const rosbag::MessageInstance& m, const sensor_msgs::Image& img, BagStamps& stamps) {
  EXPECT_EQ(img.encoding, sensor_msgs::image_encodings::TYPE_16UC1);
  EXPECT_EQ(img.header.frame_id, "camera_depth_optical_frame");
  EXPECT_EQ(img.width, 640u);
  EXPECT_EQ(img.height, 480u);
  EXPECT_EQ(img.step, 1280u);
  size_t valid = 0;
  for (size_t i = 0; i + 1 < img.data.size(); i += 2) {
    const uint16_t mm = static_cast<uint16_t>(img.data[i] | (img.data[i + 1] << 8));
    if (mm == 0) continue;
    ++valid;
    EXPECT_GE(mm, 500);
    EXPECT_LE(mm, 6000);
  }
  EXPECT_GT(valid, 640u * 480u / 2);
  EXPECT_EQ(m.getTime(), img.header.stamp);
  stamps.sensor.push_back(img.header.stamp.toSec());
}

/// The contract of the message's topic.
void expectMessage(const rosbag::MessageInstance& m, BagStamps& stamps) {
  if (auto tf = m.instantiate<tf2_msgs::TFMessage>()) {
    expectTf(m, *tf, stamps);
  } else if (auto js = m.instantiate<sensor_msgs::JointState>()) {
    ASSERT_EQ(js->name.size(), 2u);
    EXPECT_EQ(js->name[0], "ptu_pan");
    EXPECT_EQ(js->name[1], "ptu_tilt");
    EXPECT_NEAR(js->position[1], 25 * M_PI / 180, 1e-9);  // reported, without the mounting offset
    stamps.sensor.push_back(js->header.stamp.toSec());
  } else if (auto img = m.instantiate<sensor_msgs::Image>()) {
    expectDepth(m, *img, stamps);
  } else if (auto info = m.instantiate<sensor_msgs::CameraInfo>()) {
    EXPECT_EQ(info->header.frame_id, "camera_depth_optical_frame");
    EXPECT_EQ(info->width, 640u);
    EXPECT_NEAR(info->K[0], CameraModel::kinect().fx, 1e-9);
  } else if (auto scan = m.instantiate<sensor_msgs::LaserScan>()) {
    EXPECT_EQ(scan->header.frame_id, "laser");
    EXPECT_EQ(scan->ranges.size(), 361u);
    stamps.sensor.push_back(scan->header.stamp.toSec());
  }
}

}  // namespace

TEST_F(SimBag, WrittenAndReadBack) {
  const std::string path = tempBag("read_back");
  const auto summary = ros_conv::writeSimulationBag(scene_, script_, SimulatorConfig{}, path);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View all(bag);
  expectTopicTypes(all);
  std::map<std::string, size_t> counts;
  BagStamps stamps;
  for (const auto& m : all) {
    ++counts[m.getTopic()];
    ASSERT_NO_FATAL_FAILURE(expectMessage(m, stamps));
  }
  // Rates over 2 s of run: joints go on 1/30 s past the end, poses 0.1 s past that (0.00 ... 2.10 s).
  EXPECT_EQ(counts[SimTopics::kTf], 43u);
  EXPECT_EQ(counts[SimTopics::kJointStates], 61u);
  EXPECT_EQ(counts[SimTopics::kScan], 20u);
  EXPECT_EQ(counts[SimTopics::kDepth], 9u);  // 4 Hz x 2 s + the snapshot
  EXPECT_EQ(counts[SimTopics::kCameraInfo], 9u);
  EXPECT_EQ(counts[SimTopics::kTfStatic], 1u);
  EXPECT_EQ(summary.messages.at(SimTopics::kDepth), 9u);
  for (double t : stamps.sensor) {
    EXPECT_GT(t, stamps.pose.front());
    EXPECT_LT(t, stamps.pose.back());
  }
  EXPECT_NEAR(stamps.pose.front(), 10.0, 1e-9);  // script start_time
  boost::filesystem::remove(path);
}

TEST_F(SimBag, SameSeedSameBagOtherSeedOtherNoise) {
  SimulatorConfig cfg;
  const std::string a = tempBag("a"), b = tempBag("b"), c = tempBag("c");
  ros_conv::writeSimulationBag(scene_, script_, cfg, a);
  ros_conv::writeSimulationBag(scene_, script_, cfg, b);
  cfg.seed = 2;
  ros_conv::writeSimulationBag(scene_, script_, cfg, c);
  const auto da = depthBytes(a), db = depthBytes(b), dc = depthBytes(c);
  EXPECT_FALSE(da.empty());
  EXPECT_EQ(da, db);
  EXPECT_NE(da, dc);
  for (const auto& p : {a, b, c}) boost::filesystem::remove(p);
}

TEST_F(SimBag, DepthFramesAreRendersAtTheirStamps) {
  // The first depth frame equals an independent simulator advanced to that stamp and rendered noise-free
  // within the noise bound.
  SimulatorConfig cfg;
  const std::string path = tempBag("render");
  ros_conv::writeSimulationBag(scene_, script_, cfg, path);
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(SimTopics::kDepth));
  auto img = view.begin()->instantiate<sensor_msgs::Image>();
  Simulator sim(scene_, cfg, script_.start, script_.start_pan, script_.start_tilt);
  runScript(script_, sim, img->header.stamp.toSec() - script_.start_time);
  std::vector<uint16_t> mm;
  IdealDepth ideal;
  sim.renderDepth(mm, &ideal);
  KinectErrorModel model;
  size_t compared = 0;
  for (size_t i = 0; i < mm.size(); ++i) {
    const uint16_t got = static_cast<uint16_t>(img->data[2 * i] | (img->data[2 * i + 1] << 8));
    if (got == 0) continue;
    const double z = ideal.depth[i];
    EXPECT_LT(std::abs(got / 1000.0 - z), 6 * model.expectedSigma(z) + 0.002) << i;
    ++compared;
  }
  EXPECT_GT(compared, 100000u);
  boost::filesystem::remove(path);
}

TEST_F(SimBag, UnwritablePathAndBadCompressionFail) {
  EXPECT_ANY_THROW(ros_conv::writeSimulationBag(scene_, script_, SimulatorConfig{}, "/no/such/dir/x.bag"));
  ros_conv::SimBagOptions o;
  o.compression = "zip";
  EXPECT_THROW(ros_conv::writeSimulationBag(scene_, script_, SimulatorConfig{}, tempBag("z"), o), InputError);
}

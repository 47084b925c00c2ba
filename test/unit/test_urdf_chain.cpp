// urdf/thesis_robot.urdf against RobotGeometry: parsed as robot_state_publisher parses it (urdf + kdl_parser)
// and run through KDL's forward kinematics, base_footprint -> camera_depth_optical_frame must equal
// RobotGeometry::opticalInFootprint (which test_head_tf_chain checks against the thesis's eq. 5.4-5.8), and
// every transform HeadTf broadcasts must be the URDF's between the same two frames.
#include <gtest/gtest.h>
#include <urdf/model.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/ros/head_transforms.hpp"

using namespace depth_polygon_nav;

namespace {

const std::string kUrdf = std::string(DPN_SOURCE_DIR) + "/urdf/thesis_robot.urdf";

Eigen::Isometry3d toEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()(r) = f.p(r);
  }
  return t;
}

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& m) {
  const Eigen::Quaterniond q(m.rotation.w, m.rotation.x, m.rotation.y, m.rotation.z);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.toRotationMatrix();
  t.translation() = Eigen::Vector3d(m.translation.x, m.translation.y, m.translation.z);
  return t;
}

double difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::max((a.linear() - b.linear()).cwiseAbs().maxCoeff(),
                  (a.translation() - b.translation()).cwiseAbs().maxCoeff());
}

class UrdfChain : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(model_.initFile(kUrdf)) << kUrdf;
    ASSERT_TRUE(kdl_parser::treeFromUrdfModel(model_, tree_));
  }

  /// parent -> child from the URDF for the joint readings (REP-103 signs, tilt as reported).
  Eigen::Isometry3d transform(const std::string& parent, const std::string& child, double pan, double tilt) {
    KDL::Chain chain;
    EXPECT_TRUE(tree_.getChain(parent, child, chain)) << parent << " -> " << child;
    KDL::JntArray q(chain.getNrOfJoints());
    unsigned j = 0;
    for (const KDL::Segment& s : chain.segments) {
      if (s.getJoint().getType() == KDL::Joint::None) continue;
      const std::string& name = s.getJoint().getName();
      EXPECT_TRUE(name == "ptu_pan" || name == "ptu_tilt") << name;
      q(j++) = name == "ptu_pan" ? pan : tilt;
    }
    KDL::Frame f;
    EXPECT_GE(KDL::ChainFkSolverPos_recursive(chain).JntToCart(q, f), 0);
    return toEigen(f);
  }

  urdf::Model model_;
  KDL::Tree tree_;
};

struct Joints {
  double pan, tilt;
};

const std::vector<Joints> kJoints = {{0, 0}, {0, 45 * M_PI / 180}, {0.9, 0.3}, {-1.4, -0.2}, {2.5, 0.8}, {-0.3, -0.7}};

}  // namespace

TEST_F(UrdfChain, HasTheHeadJointsAndRgbdLaunchFrames) {
  for (const char* link : {"base_footprint", "base_link", "ptu_base", "ptu_pan_link", "ptu_tilt_link", "ptu_link",
                           "camera_link", "camera_depth_frame", "camera_depth_optical_frame"})
    EXPECT_TRUE(model_.getLink(link)) << link;
  EXPECT_EQ(model_.getRoot()->name, "base_footprint");
  for (const char* joint : {"ptu_pan", "ptu_tilt"}) {
    ASSERT_TRUE(model_.getJoint(joint)) << joint;
    EXPECT_EQ(model_.getJoint(joint)->type, urdf::Joint::REVOLUTE) << joint;
  }
  EXPECT_EQ(model_.getLink("camera_depth_optical_frame")->getParent()->name, "camera_depth_frame");
  EXPECT_EQ(model_.getLink("camera_depth_frame")->getParent()->name, "camera_link");
  // The joints robot_state_publisher moves are exactly HeadTf's two.
  EXPECT_EQ(tree_.getNrOfJoints(), 2u);
}

TEST_F(UrdfChain, OpticalInFootprintEqualsRobotGeometry) {
  const RobotGeometry g;
  for (const Joints& j : kJoints) {
    const Eigen::Isometry3d urdf = transform("base_footprint", "camera_depth_optical_frame", j.pan, j.tilt);
    const Eigen::Isometry3d ours = g.opticalInFootprint(j.pan, j.tilt);
    EXPECT_LT(difference(urdf, ours), 1e-9) << "pan " << j.pan << " tilt " << j.tilt << "\n"
                                            << urdf.matrix() << "\nvs\n"
                                            << ours.matrix();
  }
}

TEST_F(UrdfChain, EveryHeadTfTransformIsTheUrdfs) {
  // Same frame names and the same transform between them, so either publisher can be the one on a robot.
  const RobotGeometry g;
  const ros_conv::HeadFrames frames;
  for (const Joints& j : kJoints) {
    std::vector<geometry_msgs::TransformStamped> all = ros_conv::headStaticTransforms(g, frames, ros::Time(1.0));
    for (const auto& t : ros_conv::headJointTransforms(frames, {j.pan, j.tilt}, ros::Time(1.0))) all.push_back(t);
    ASSERT_EQ(all.size(), 8u);
    for (const auto& t : all) {
      const Eigen::Isometry3d urdf = transform(t.header.frame_id, t.child_frame_id, j.pan, j.tilt);
      EXPECT_LT(difference(urdf, toEigen(t.transform)), 1e-9) << t.header.frame_id << " -> " << t.child_frame_id;
    }
  }
}

TEST_F(UrdfChain, CommandedFortyFiveLooksFiftyThreeDown) {
  // Independent of RobotGeometry: the tilt offset is in the URDF, not only in the nodelet.
  const Eigen::Isometry3d optical = transform("base_footprint", "camera_depth_optical_frame", 0, 45 * M_PI / 180);
  const Eigen::Vector3d axis = optical.linear().col(2);  // optical z = viewing direction
  EXPECT_NEAR(std::asin(-axis.z()) * 180 / M_PI, 53.0, 1e-6);
}

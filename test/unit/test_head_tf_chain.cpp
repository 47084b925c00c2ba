// The sensor head's tf chain against the thesis's rigid body motion (eq. 5.4-5.8): R_net and T_net
// computed from its Euler angles must equal what tf2 composes from the transforms HeadTf broadcasts.
#include <gtest/gtest.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>

#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/ros/head_transforms.hpp"

using namespace depth_polygon_nav;

namespace {

geometry_msgs::TransformStamped stamped(const Eigen::Isometry3d& t, const std::string& parent,
                                        const std::string& child) {
  return ros_conv::stampedTransform(t, parent, child, ros::Time(10.0));
}

struct ThesisPose {
  double x, y, theta;  // localization
  double pan, tilt;    // joint readings (REP-103 signs, tilt as reported)
};

}  // namespace

class HeadChain : public ::testing::TestWithParam<ThesisPose> {};

TEST_P(HeadChain, MatchesThesisEquations) {
  const ThesisPose q = GetParam();
  const RobotGeometry g;

  // What tf2 composes from the broadcast pieces.
  tf2::BufferCore buffer;
  Eigen::Isometry3d world_T_footprint = Eigen::Isometry3d::Identity();
  world_T_footprint.translation() = Eigen::Vector3d(q.x, q.y, 0);
  world_T_footprint.linear() = Eigen::AngleAxisd(q.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  buffer.setTransform(stamped(world_T_footprint, "world", "base_footprint"), "test");
  // Exactly what the HeadTf nodelet broadcasts.
  const ros_conv::HeadFrames frames;
  for (const auto& t : ros_conv::headStaticTransforms(g, frames, ros::Time(10.0))) buffer.setTransform(t, "test", true);
  for (const auto& t : ros_conv::headJointTransforms(frames, {q.pan, q.tilt}, ros::Time(10.0)))
    buffer.setTransform(t, "test");
  // optical <- world: P^c = R P^w + T, the form of eq. 5.5.
  const Eigen::Isometry3d camera_T_world =
      tf2::transformToEigen(buffer.lookupTransform("camera_depth_optical_frame", "world", ros::Time(10.0)));

  // The thesis: P^child = R (P^parent - T) with R the transpose of the Euler matrix (columns = child axes).
  const double theta_pan = -q.pan, theta_tilt = -(q.tilt + g.tilt_offset);  // the thesis PTU's signs
  const Eigen::Matrix3d R_wr = thesisRotation(0.0, 0.0, q.theta).transpose();
  const Eigen::Matrix3d R_rp = thesisRotation(M_PI / 2 - theta_pan, -theta_tilt, -M_PI / 2).transpose();
  const Eigen::Matrix3d R_pc = thesisRotation(M_PI / 2, M_PI / 2, M_PI - g.epsilon).transpose();
  const Eigen::Vector3d T_wr(q.x, q.y, g.base_height);  // eq. 5.9
  const Eigen::Vector3d T_rp = g.ptu_offset, T_pc = g.camera_offset;
  const Eigen::Matrix3d R_net = R_pc * R_rp * R_wr;                                             // eq. 5.6
  const Eigen::Vector3d T_net = -R_pc * R_rp * R_wr * T_wr - R_pc * R_rp * T_rp - R_pc * T_pc;  // eq. 5.7

  EXPECT_LT((camera_T_world.linear() - R_net).cwiseAbs().maxCoeff(), 1e-9) << "\n"
                                                                           << camera_T_world.linear() << "\nvs\n"
                                                                           << R_net;
  EXPECT_LT((camera_T_world.translation() - T_net).cwiseAbs().maxCoeff(), 1e-9)
      << camera_T_world.translation().transpose() << " vs " << T_net.transpose();

  // eq. 5.8 and our optical-in-footprint shortcut give the same world point for a camera point.
  const Eigen::Vector3d Pc(0.3, -0.2, 2.0);
  const Eigen::Vector3d Pw = R_net.inverse() * (Pc - T_net);
  const Eigen::Vector3d ours = world_T_footprint * g.opticalInFootprint(q.pan, q.tilt) * Pc;
  EXPECT_LT((Pw - ours).norm(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Poses, HeadChain,
                         ::testing::Values(ThesisPose{0, 0, 0, 0, 0}, ThesisPose{1.5, -2.0, 0.7, 0, 45 * M_PI / 180},
                                           ThesisPose{-3, 4, -2.5, 0.9, 0.3}, ThesisPose{0.2, 0.1, 3.0, -1.4, -0.2}));

TEST(HeadGeometry, CommandedFortyFiveLooksFiftyThreeDown) {
  const RobotGeometry g;
  const Eigen::Isometry3d opt = g.opticalInFootprint(0.0, 45 * M_PI / 180);
  const Eigen::Vector3d axis = opt.linear().col(2);  // optical z = viewing direction
  const double down = std::asin(-axis.z()) * 180 / M_PI;
  EXPECT_NEAR(down, 53.0, 1e-6);
  EXPECT_GT(axis.x(), 0.0);  // still forward
  // Camera height: 0.24 + 1.1 + rotated camera offset.
  EXPECT_NEAR(opt.translation().z(),
              0.24 + 1.1 + (g.ptuBaseToPtuLink(0, 45 * M_PI / 180).linear() * g.camera_offset).z(), 1e-12);
}

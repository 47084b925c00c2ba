// The simulated odometry drifts as configured, and map -> odom always closes the loop to the true pose.
#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "depth_polygon_nav/sim/simulator.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {

Simulator drive(const OdometryDrift& drift, const Twist2& cmd, double seconds) {
  SimulatorConfig cfg;
  cfg.odometry = drift;
  Simulator sim(io::loadScene("../config/scenes/thesis_room.yaml"), cfg, Pose2{1.0, 0.5, 0.3});
  sim.robot().setCommand(cmd);
  sim.advanceTo(seconds);
  return sim;
}

void expectComposesToTruth(const Simulator& sim) {
  const Eigen::Isometry3d composed = sim.mapToOdom() * sim.odomToFootprint();
  EXPECT_TRUE(composed.isApprox(sim.worldToFootprint(), 1e-9));
}

}  // namespace

TEST(SimOdometry, WithoutDriftOdomIsMap) {
  const Simulator sim = drive({}, {0.4, 0.0, 0.2}, 3.0);
  EXPECT_TRUE(sim.mapToOdom().isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  EXPECT_NEAR(sim.odometryPose().x, sim.robot().pose().x, 1e-9);
  EXPECT_NEAR(sim.odometryPose().yaw, sim.robot().pose().yaw, 1e-9);
}

TEST(SimOdometry, ScaleErrorLengthensTheDistance) {
  const Simulator sim = drive({0.05, 0.0}, {0.5, 0.0, 0.0}, 2.0);  // 1 m straight ahead
  const Pose2& truth = sim.robot().pose();
  const Pose2& odom = sim.odometryPose();
  const double driven = std::hypot(truth.x - 1.0, truth.y - 0.5);
  EXPECT_NEAR(driven, 1.0, 0.02);
  EXPECT_NEAR(std::hypot(odom.x - 1.0, odom.y - 0.5), 1.05 * driven, 1e-6);
  EXPECT_NEAR(odom.yaw, truth.yaw, 1e-9);
  EXPECT_FALSE(sim.mapToOdom().isApprox(Eigen::Isometry3d::Identity(), 1e-6));
  expectComposesToTruth(sim);
}

TEST(SimOdometry, YawDriftGrowsWithDistance) {
  const Simulator sim = drive({0.0, 0.02}, {0.5, 0.0, 0.0}, 4.0);
  const Pose2& truth = sim.robot().pose();
  const double driven = std::hypot(truth.x - 1.0, truth.y - 0.5);
  EXPECT_NEAR(sim.odometryPose().yaw - truth.yaw, 0.02 * driven, 1e-6);
  expectComposesToTruth(sim);
}

TEST(SimOdometry, AbsurdDriftIsRefused) {
  OdometryDrift d;
  d.scale_error = 0.9;
  EXPECT_THROW(d.validate(), ParameterError);
  d = {};
  d.yaw_drift = std::nan("");
  EXPECT_THROW(d.validate(), ParameterError);
}

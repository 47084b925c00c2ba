#include "depth_polygon_nav/sim/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "depth_polygon_nav/sim/projector_shadow.hpp"

namespace depth_polygon_nav::sim {

namespace {
std::mt19937 seeded(uint64_t seed, uint32_t stream) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32), stream};
  return std::mt19937(seq);
}

Eigen::Isometry3d planarPose(const Pose2& p, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.x, p.y, z);
  t.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

/// `odom` moved by the body-frame motion from `before` to `after`, with the drift's errors.
Pose2 driftedStep(const Pose2& odom, const Pose2& before, const Pose2& after, const OdometryDrift& drift) {
  const double dx = after.x - before.x, dy = after.y - before.y;
  const double c = std::cos(before.yaw), s = std::sin(before.yaw);
  const double fx = (c * dx + s * dy) * (1.0 + drift.scale_error);  // body frame at `before`
  const double fy = (-s * dx + c * dy) * (1.0 + drift.scale_error);
  const double dyaw = std::remainder(after.yaw - before.yaw, 2 * M_PI) + drift.yaw_drift * std::hypot(dx, dy);
  const double oc = std::cos(odom.yaw), os = std::sin(odom.yaw);
  return {odom.x + oc * fx - os * fy, odom.y + os * fx + oc * fy, odom.yaw + dyaw};
}
}  // namespace

void OdometryDrift::validate() const {
  if (!(std::isfinite(scale_error) && std::abs(scale_error) < 0.5))
    throw ParameterError("odometry scale_error must be in (-0.5, 0.5), got " + std::to_string(scale_error));
  if (!(std::isfinite(yaw_drift) && std::abs(yaw_drift) < 1.0))
    throw ParameterError("odometry yaw_drift must be in (-1, 1) rad/m, got " + std::to_string(yaw_drift));
}

void SimulatorConfig::validate() const {
  camera.validate();
  geometry.validate();
  kinect.validate();
  laser.validate();
  robot.validate();
  ptu.validate();
  odometry.validate();
  if (!laser_offset.allFinite()) throw InputError("laser offset is not finite");
  if (!(max_step > 0)) throw InputError("simulator max_step must be positive");
  if (!(projector_baseline >= 0 && projector_baseline < 1)) throw InputError("projector_baseline must be in [0, 1) m");
}

Simulator::Simulator(Scene scene, const SimulatorConfig& config, const Pose2& start, double pan, double tilt)
    : scene_(std::move(scene)),
      config_(config),
      robot_(config.robot, start),
      ptu_(config.ptu, pan, tilt),
      renderer_(config.camera),
      kinect_(config.kinect),
      laser_(config.laser),
      depth_rng_(seeded(config.seed, 1)),
      laser_rng_(seeded(config.seed, 2)),
      odom_pose_(start) {
  config_.validate();
  scene_.validate();
}

bool Simulator::advanceTo(double t) {
  bool free = true;
  while (time_ < t) {
    const double dt = std::min(config_.max_step, t - time_);
    const Pose2 before = robot_.pose();
    const bool was_hit = config_.stop_at_obstacles && inCollision();
    robot_.step(dt);
    ptu_.step(dt);
    time_ = (t - time_ <= config_.max_step) ? t : time_ + dt;
    if (config_.stop_at_obstacles && !was_hit && inCollision()) {
      bumped_into_ = touching();
      robot_.setPose(before);
      robot_.setCommand(Twist2{});
      free = false;
    }
    odom_pose_ = driftedStep(odom_pose_, before, robot_.pose(), config_.odometry);
  }
  return free;
}

Eigen::Isometry3d Simulator::worldToFootprint() const { return planarPose(robot_.pose(), scene_.floor_height); }

Eigen::Isometry3d Simulator::odomToFootprint() const { return planarPose(odom_pose_, scene_.floor_height); }

Eigen::Isometry3d Simulator::mapToOdom() const { return worldToFootprint() * odomToFootprint().inverse(); }

Eigen::Isometry3d Simulator::baseLinkToLaser() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = config_.laser_offset;
  return t;
}

Eigen::Isometry3d Simulator::worldToOptical() const {
  return worldToFootprint() * config_.geometry.opticalInFootprint(ptu_.pan(), ptu_.tilt());
}

void Simulator::renderDepth(std::vector<uint16_t>& millimetres, IdealDepth* ideal) {
  IdealDepth& target = ideal ? *ideal : scratch_;
  const Shapes shapes = shapesNow();
  const Eigen::Isometry3d pose = worldToOptical();
  renderer_.render(shapes, pose, target, scene_.floor_height);
  if (config_.projector_baseline > 0) {
    renderer_.render(shapes, projectorPose(pose, config_.projector_baseline), projector_view_, scene_.floor_height);
    applyProjectorShadow(target, projector_view_, config_.camera, config_.projector_baseline);
  }
  kinect_.apply(target, depth_rng_, millimetres);
}

std::vector<float> Simulator::scan() {
  const Eigen::Isometry3d world_T_laser =
      worldToFootprint() * config_.geometry.baseFootprintToBaseLink() * baseLinkToLaser();
  const Eigen::Vector3d o = world_T_laser.translation();
  return laser_.scan(shapesNow(), Point2(o.x(), o.y()), robot_.pose().yaw, o.z() - scene_.floor_height, &laser_rng_);
}

std::string Simulator::touching() const {
  GroundTruthParams band;
  band.h_max = config_.geometry.base_height + config_.geometry.ptu_offset.z();  // the robot's own height
  const auto fp = groundTruth(scene_, time_, band);
  const Pose2& p = robot_.pose();
  const Footprint* hit = footprintHit(Point2(p.x, p.y), config_.robot.radius, fp);
  return hit ? (hit->name.empty() ? std::string("an unnamed object") : hit->name) : std::string();
}

}  // namespace depth_polygon_nav::sim

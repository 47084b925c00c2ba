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
}  // namespace

void SimulatorConfig::validate() const {
  camera.validate();
  geometry.validate();
  kinect.validate();
  laser.validate();
  robot.validate();
  ptu.validate();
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
      laser_rng_(seeded(config.seed, 2)) {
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
      robot_.setPose(before);
      robot_.setCommand(Twist2{});
      free = false;
    }
  }
  return free;
}

Eigen::Isometry3d Simulator::worldToFootprint() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  const Pose2& p = robot_.pose();
  t.translation() = Eigen::Vector3d(p.x, p.y, scene_.floor_height);
  t.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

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
  return laser_.scan(shapesNow(), Point2(o.x(), o.y()), robot_.pose().yaw, o.z() - scene_.floor_height,
                     &laser_rng_);
}

bool Simulator::inCollision() const {
  GroundTruthParams band;
  band.h_max = config_.geometry.base_height + config_.geometry.ptu_offset.z();  // the robot's own height
  const auto fp = groundTruth(scene_, time_, band);
  const Pose2& p = robot_.pose();
  return discHitsFootprints(Point2(p.x, p.y), config_.robot.radius, fp);
}

}  // namespace depth_polygon_nav::sim

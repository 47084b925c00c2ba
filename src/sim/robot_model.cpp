#include "depth_polygon_nav/sim/robot_model.hpp"

#include <algorithm>
#include <cmath>

#include "depth_polygon_nav/perception/camera_model.hpp"

namespace depth_polygon_nav::sim {

DriveMode driveModeFromString(const std::string& s) {
  if (s == "differential") return DriveMode::kDifferential;
  if (s == "holonomic") return DriveMode::kHolonomic;
  throw InputError("drive mode '" + s + "' is neither 'differential' nor 'holonomic'");
}

void RobotParams::validate() const {
  if (!(radius > 0 && max_linear > 0 && max_angular > 0))
    throw InputError("robot radius and speed limits must be positive");
}

RobotModel::RobotModel(const RobotParams& params, const Pose2& start) : params_(params), pose_(start) {
  params_.validate();
}

void RobotModel::setCommand(const Twist2& cmd) {
  auto clamp = [](double v, double lim) { return std::isfinite(v) ? std::clamp(v, -lim, lim) : 0.0; };
  cmd_.vx = clamp(cmd.vx, params_.max_linear);
  cmd_.vy = params_.drive == DriveMode::kHolonomic ? clamp(cmd.vy, params_.max_linear) : 0.0;
  cmd_.wz = clamp(cmd.wz, params_.max_angular);
}

void RobotModel::step(double dt) {
  if (!(dt > 0)) return;
  const double th = pose_.yaw, w = cmd_.wz;
  double dx, dy;  // displacement in the frame at the start of the step
  if (std::abs(w) < 1e-9) {
    dx = cmd_.vx * dt;
    dy = cmd_.vy * dt;
  } else {
    const double s = std::sin(w * dt), c = std::cos(w * dt);
    dx = (cmd_.vx * s - cmd_.vy * (1 - c)) / w;
    dy = (cmd_.vx * (1 - c) + cmd_.vy * s) / w;
  }
  pose_.x += std::cos(th) * dx - std::sin(th) * dy;
  pose_.y += std::sin(th) * dx + std::cos(th) * dy;
  pose_.yaw = std::remainder(th + w * dt, 2 * 3.14159265358979323846);
}

void PanTiltParams::validate() const {
  if (!(max_speed > 0 && pan_max > pan_min && tilt_max > tilt_min)) throw InputError("pan/tilt limits are invalid");
}

PanTiltModel::PanTiltModel(const PanTiltParams& params, double pan, double tilt) : params_(params) {
  params_.validate();
  pan_ = target_pan_ = std::clamp(pan, params_.pan_min, params_.pan_max);
  tilt_ = target_tilt_ = std::clamp(tilt, params_.tilt_min, params_.tilt_max);
}

void PanTiltModel::setTarget(double pan, double tilt) {
  if (std::isfinite(pan)) target_pan_ = std::clamp(pan, params_.pan_min, params_.pan_max);
  if (std::isfinite(tilt)) target_tilt_ = std::clamp(tilt, params_.tilt_min, params_.tilt_max);
}

void PanTiltModel::step(double dt) {
  if (!(dt > 0)) return;
  auto move = [&](double& q, double target, double& vel) {
    const double step = std::clamp(target - q, -params_.max_speed * dt, params_.max_speed * dt);
    vel = step / dt;
    q = std::abs(target - q) <= params_.max_speed * dt ? target : q + step;
  };
  move(pan_, target_pan_, pan_vel_);
  move(tilt_, target_tilt_, tilt_vel_);
}

}  // namespace depth_polygon_nav::sim

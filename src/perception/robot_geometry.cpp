#include "depth_polygon_nav/perception/robot_geometry.hpp"

#include <cmath>

#include "depth_polygon_nav/perception/camera_model.hpp"

namespace depth_polygon_nav {

void RobotGeometry::validate() const {
  bool ok = std::isfinite(base_height) && ptu_offset.allFinite() && camera_offset.allFinite() &&
            std::isfinite(epsilon) && std::isfinite(tilt_offset);
  if (!ok) throw InputError("robot geometry has a non-finite value");
}

Eigen::Isometry3d RobotGeometry::baseFootprintToBaseLink() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(0, 0, base_height);
  return t;
}

Eigen::Isometry3d RobotGeometry::baseLinkToPtuBase() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = ptu_offset;
  return t;
}

namespace {

Eigen::Isometry3d rotation(double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  return t;
}

}  // namespace

Eigen::Isometry3d RobotGeometry::ptuBaseToPanLink(double pan) { return rotation(pan, Eigen::Vector3d::UnitZ()); }

Eigen::Isometry3d RobotGeometry::panLinkToTiltLink(double reported_tilt) {
  return rotation(reported_tilt, Eigen::Vector3d::UnitY());
}

Eigen::Isometry3d RobotGeometry::tiltLinkToPtuLink() const { return rotation(tilt_offset, Eigen::Vector3d::UnitY()); }

Eigen::Isometry3d RobotGeometry::ptuBaseToPtuLink(double pan, double reported_tilt) const {
  return ptuBaseToPanLink(pan) * panLinkToTiltLink(reported_tilt) * tiltLinkToPtuLink();
}

Eigen::Isometry3d RobotGeometry::ptuLinkToCameraLink() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = camera_offset;
  t.linear() = Eigen::AngleAxisd(-epsilon, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return t;
}

Eigen::Isometry3d RobotGeometry::cameraLinkToOptical() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Columns: optical x = -body y, optical y = -body z, optical z = body x.
  t.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return t;
}

Eigen::Isometry3d RobotGeometry::opticalInFootprint(double pan, double reported_tilt) const {
  return baseFootprintToBaseLink() * baseLinkToPtuBase() * ptuBaseToPtuLink(pan, reported_tilt) *
         ptuLinkToCameraLink() * cameraLinkToOptical();
}

Eigen::Matrix3d thesisRotation(double alpha, double beta, double gamma) {
  return (Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(gamma, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

}  // namespace depth_polygon_nav

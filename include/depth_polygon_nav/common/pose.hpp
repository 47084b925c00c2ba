// Poses from the numbers users type: x, y, z and roll, pitch, yaw (REP-103 fixed axes: R = Rz Ry Rx).
#pragma once

#include <Eigen/Geometry>

namespace depth_polygon_nav {

inline Eigen::Isometry3d poseFromXyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return t;
}

}  // namespace depth_polygon_nav

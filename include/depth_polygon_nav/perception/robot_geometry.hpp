// The sensor head of the thesis robot (ch. 5.3): world -> robot -> pan/tilt unit -> Kinect camera.
//
// Frames (REP-103/105): base_footprint on the floor under the robot (the localization's pose), base_link
// at base_height above it, ptu_base fixed on the robot, ptu_pan_link turned by the pan joint, ptu_tilt_link
// by the tilt joint as reported, ptu_link the head as it really points (tilt_offset further down),
// camera_link the Kinect body (x forward, z up), and the optical frame (x right, y down, z forward).
// urdf/thesis_robot.urdf describes the same links and joints.
//
// Joint convention: `pan` turns the head counter-clockwise seen from above and `tilt` lowers the view
// (REP-103 yaw and pitch). The thesis's pan/tilt unit reports the opposite signs (theta_pan = -pan,
// theta_tilt = -tilt); thesisRotation() takes its angles as written there.
#pragma once

#include <Eigen/Geometry>

namespace depth_polygon_nav {

struct RobotGeometry {
  double base_height = 0.24;                              ///< T_w^r z (eq. 5.9)
  Eigen::Vector3d ptu_offset{0.156, 0.0, 1.1};            ///< T_r^ptu (eq. 5.9)
  Eigen::Vector3d camera_offset{0.0, 0.011, 0.117};       ///< T_ptu^c (eq. 5.9)
  double epsilon = 2.2 * 3.14159265358979323846 / 180.0;  ///< mounting roll correction of the Kinect (rad)
  /// Actual minus reported tilt (rad): commanded 45 degrees down, the head really looks 53 degrees down.
  double tilt_offset = 8.0 * 3.14159265358979323846 / 180.0;

  /// Throws InputError (camera_model.hpp) when a value is not finite.
  void validate() const;

  Eigen::Isometry3d baseFootprintToBaseLink() const;
  Eigen::Isometry3d baseLinkToPtuBase() const;
  /// The pan joint: about z.
  static Eigen::Isometry3d ptuBaseToPanLink(double pan);
  /// The tilt joint as reported: about the panned y axis.
  static Eigen::Isometry3d panLinkToTiltLink(double reported_tilt);
  /// The reported tilt's error: tilt_offset further about y.
  Eigen::Isometry3d tiltLinkToPtuLink() const;
  /// The three above: pan about z, then tilt about the panned y axis, `reported_tilt` + tilt_offset.
  Eigen::Isometry3d ptuBaseToPtuLink(double pan, double reported_tilt) const;
  /// Translation T_ptu^c and the roll correction -epsilon about the body's x axis.
  Eigen::Isometry3d ptuLinkToCameraLink() const;
  /// Body (x forward, y left, z up) to optical (x right, y down, z forward).
  static Eigen::Isometry3d cameraLinkToOptical();

  /// Optical frame in base_footprint for the given joint readings.
  Eigen::Isometry3d opticalInFootprint(double pan, double reported_tilt) const;
};

/// The thesis's Euler rotation (fig. 5.4, z-x-z): alpha about z, beta about the line of nodes, gamma about
/// the new z. Its columns are the rotated frame's axes in the fixed frame.
Eigen::Matrix3d thesisRotation(double alpha, double beta, double gamma);

}  // namespace depth_polygon_nav

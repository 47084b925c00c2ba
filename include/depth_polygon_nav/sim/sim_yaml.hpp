// Scene and script files of the simulator (YAML). Formats, lengths in metres, angles in degrees:
//
// scene:  name: S
//         objects:            # every object: type, name, material (normal | dark | bright), optional motion
//           - {type: wall, from: [x, y], to: [x, y], thickness: 0.1, height: 2.5}
//           - {type: box, center: [x, y], size: [sx, sy, sz], z: 0, yaw_deg: 0}       # z = bottom height
//           - {type: cylinder, center: [x, y], radius: r, height: h, z: 0}
//           - {type: table, center: [x, y], size: [sx, sy], height: 0.75, top: 0.04, leg: 0.05, yaw_deg: 0}
//           - {type: chair, center: [x, y], yaw_deg: 0, seat: 0.45, seat_height: 0.45, back_height: 0.9}
//                                                              # the back is on the chair's -x side
//           - {type: shelf, center: [x, y], size: [sx, sy, sz], boards: 5, yaw_deg: 0}  # open towards +x
//           - {type: hanging, center: [x, y], size: [sx, sy], z_min: 0.6, z_max: 1.7, yaw_deg: 0}
//           - {type: person, center: [x, y], radius: 0.22, height: 1.75}
//         motion: {waypoints: [[x, y], ...], speed: 1.0, mode: back_and_forth | loop | once, start_time: 0}
//                 (the object's center follows the waypoints; center defaults to the first one)
//
// script: name: T
//         drive: differential | holonomic
//         start: {x: 0, y: 0, yaw_deg: 0}
//         start_time: 10.0                      # ROS time (s) of the first message
//         head: {pan_deg: 0, tilt_deg: 25}      # reported angles: tilt positive = looking down
//         rates: {pose: 20, joint_states: 30, scan: 10, depth: 0}   # Hz
//         segments:
//           - {duration: 1.0, vx: 0, vy: 0, wz_deg: 0, pan_deg: 90, tilt_deg: 25, depth_rate: 5, snapshot: true}
//
// Unknown keys are errors (they are usually typos); messages name the file and the entry.
#pragma once

#include <string>

#include "depth_polygon_nav/sim/scene.hpp"
#include "depth_polygon_nav/sim/script.hpp"
#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

/// Throws FileError for an unreadable file or a malformed entry.
sim::Scene loadScene(const std::string& path);
sim::Scene sceneFromYamlText(const std::string& text, const std::string& what = "scene");
sim::Script loadScript(const std::string& path);
sim::Script scriptFromYamlText(const std::string& text, const std::string& what = "script");

}  // namespace depth_polygon_nav::io

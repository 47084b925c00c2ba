# The thesis's start-up sweep (sec. 3.1.6): six depth frames from left (+90 deg) to right (-90 deg), 36 deg
# apart so neighbouring 57-deg views overlap, with the head settled for each frame; then the robot drives
# towards the door between the two chairs while depth streams at 5 Hz.
#
# Reported tilt 25 deg down (33 deg actual with the 8 deg offset): the view spans 11.5-54.5 deg below the
# horizon from 1.46 m, so the floor is seen from about 1.0 m to 7 m ahead and 0.5 m tall obstacles from
# about 0.7 m; everything the thesis keeps (0.5-3.5 m depth) is in the image.
name: thesis_sweep
scene: thesis_room.yaml
drive: differential
start: {x: 0.0, y: 0.0, yaw_deg: 0}
start_time: 10.0
head: {pan_deg: 90, tilt_deg: 25}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 0}
segments:
  - {duration: 1.0, pan_deg: 90,  snapshot: true}
  - {duration: 1.0, pan_deg: 54,  snapshot: true}
  - {duration: 1.0, pan_deg: 18,  snapshot: true}
  - {duration: 1.0, pan_deg: -18, snapshot: true}
  - {duration: 1.0, pan_deg: -54, snapshot: true}
  - {duration: 1.0, pan_deg: -90, snapshot: true}
  - {duration: 2.0, pan_deg: 0, depth_rate: 5}
  - {duration: 4.0, vx: 0.3, depth_rate: 5}
  - {duration: 2.0, vx: 0.2, wz_deg: 10, depth_rate: 5}
  - {duration: 2.0, vx: 0.2, wz_deg: -10, depth_rate: 5}
  - {duration: 1.0, depth_rate: 5}

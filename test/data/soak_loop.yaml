# Five seconds in the thesis room at the Kinect's 30 Hz, the robot turning on the spot while the head pans back:
# the bag the soak rostest loops (test/rostest/soak.test, make soak). The view sweeps over the chairs and the
# walls, so the world model forgets and adds points in every frame.
name: soak_loop
scene: thesis_room.yaml
drive: differential
start: {x: 0.0, y: 0.0, yaw_deg: 0}
start_time: 10.0
head: {pan_deg: 0, tilt_deg: 25}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 30}
segments:
  - {duration: 2.5, wz_deg: 20, pan_deg: -30}
  - {duration: 2.5, wz_deg: -20, pan_deg: 0}

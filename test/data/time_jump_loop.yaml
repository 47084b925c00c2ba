# Four seconds in the thesis room, depth at 10 Hz from the first instant: the bag the time-jump rostest loops
# (every loop sends ROS time back to start_time; the test also plays a copy starting at 60 s, so the first jump
# back is longer than the nodelets' 30 s tf caches).
name: time_jump_loop
scene: thesis_room.yaml
drive: differential
start: {x: 0.0, y: 0.0, yaw_deg: 0}
start_time: 10.0
head: {pan_deg: 0, tilt_deg: 25}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 10}
segments:
  - {duration: 1.0}
  - {duration: 2.0, vx: 0.2}
  - {duration: 1.0, wz_deg: 10}

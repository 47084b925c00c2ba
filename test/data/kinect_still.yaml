# Two seconds standing in the thesis room with the head looking ahead, depth at the Kinect's 30 Hz: the
# recording the FreenectDriver rostest plays through fakenect.
name: kinect_still
scene: thesis_room.yaml
drive: differential
start: {x: 0.0, y: 0.0, yaw_deg: 0}
head: {pan_deg: 0, tilt_deg: 10}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 30}
segments:
  - {duration: 2.0}

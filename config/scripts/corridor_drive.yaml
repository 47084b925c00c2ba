# Down the corridor at 0.4 m/s with the head looking ahead, depth at 5 Hz.
name: corridor_drive
scene: corridor.yaml
drive: differential
start: {x: 0.0, y: 0.0, yaw_deg: 0}
head: {pan_deg: 0, tilt_deg: 25}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 5}
segments:
  - {duration: 1.0}
  - {duration: 12.0, vx: 0.4}
  - {duration: 1.0}

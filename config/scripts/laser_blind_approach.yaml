# Slowly towards the table whose top the laser passes under; the head looks ahead, then a short pan to each
# side shows the low box and the overhangs.
name: laser_blind_approach
scene: laser_blind.yaml
drive: differential
start: {x: 0.0, y: 0.0, yaw_deg: 0}
head: {pan_deg: 0, tilt_deg: 25}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 5}
segments:
  - {duration: 1.0}
  - {duration: 4.0, vx: 0.15}
  - {duration: 1.5, pan_deg: 40}
  - {duration: 2.0, pan_deg: -40}
  - {duration: 1.5, pan_deg: 0}

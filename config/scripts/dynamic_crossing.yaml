# The robot drives slowly into the hall while a person crosses in front of it; holonomic drive, as the
# thesis's planner assumes, with a small sideways drift.
name: dynamic_crossing
scene: dynamic.yaml
drive: holonomic
start: {x: 0.0, y: 0.0, yaw_deg: 0}
head: {pan_deg: 0, tilt_deg: 25}
rates: {pose: 20, joint_states: 30, scan: 10, depth: 5}
segments:
  - {duration: 1.0}
  - {duration: 5.0, vx: 0.2, vy: 0.05}
  - {duration: 2.0}

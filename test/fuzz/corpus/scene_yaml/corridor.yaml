# A 2 m wide, 12 m long corridor with things standing along its walls: boxes, a bin, a dark (IR-absorbing)
# cabinet the Kinect does not see but the laser does, a bench and a door recess.
name: corridor
description: straight corridor with clutter along the walls
objects:
  - {type: wall, name: left_wall_a,  from: [-1.0, 1.0], to: [5.0, 1.0]}
  - {type: wall, name: left_wall_b,  from: [6.0, 1.0],  to: [12.0, 1.0]}
  - {type: wall, name: recess_back,  from: [5.0, 1.5],  to: [6.0, 1.5]}
  - {type: wall, name: recess_a,     from: [5.0, 1.0],  to: [5.0, 1.5]}
  - {type: wall, name: recess_b,     from: [6.0, 1.0],  to: [6.0, 1.5]}
  - {type: wall, name: right_wall,   from: [-1.0, -1.0], to: [12.0, -1.0]}
  - {type: wall, name: start_wall,   from: [-1.0, -1.0], to: [-1.0, 1.0]}
  - {type: wall, name: end_wall,     from: [12.0, -1.0], to: [12.0, 1.0]}
  - {type: box, name: carton, center: [2.5, -0.7], size: [0.5, 0.4, 0.45]}
  - {type: cylinder, name: bin, center: [4.0, 0.75], radius: 0.17, height: 0.6}
  - {type: box, name: dark_cabinet, center: [7.0, -0.75], size: [0.8, 0.4, 1.1], material: dark}
  - {type: table, name: bench, center: [9.0, 0.75], size: [1.2, 0.4], height: 0.45}
  - {type: box, name: bright_panel, center: [10.5, -0.93], size: [0.6, 0.04, 0.9], z: 0.4, material: bright}

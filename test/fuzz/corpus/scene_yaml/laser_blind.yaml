# Obstacles a laser 0.3 m above the floor misses and the Kinect sees: a table top on thin legs, a shelf
# board hanging from the wall, a low box below the scan plane, a bench seat, and an overhanging cabinet.
name: laser_blind
description: table tops, overhangs and low boxes outside the laser plane
objects:
  - {type: wall, name: left_wall,  from: [-1.0, 2.0], to: [6.0, 2.0]}
  - {type: wall, name: right_wall, from: [-1.0, -2.0], to: [6.0, -2.0]}
  - {type: wall, name: end_wall,   from: [6.0, -2.0], to: [6.0, 2.0]}
  - {type: wall, name: back_wall,  from: [-1.0, -2.0], to: [-1.0, 2.0]}
  - {type: table, name: table, center: [2.6, 0.2], size: [1.2, 0.8], height: 0.75, leg: 0.04}
  - {type: box, name: low_box, center: [1.6, -0.9], size: [0.5, 0.5, 0.2]}
  - {type: hanging, name: wall_shelf, center: [3.5, 1.75], size: [1.2, 0.5], z_min: 0.9, z_max: 0.95}
  - {type: hanging, name: wall_cabinet, center: [4.6, -1.7], size: [0.9, 0.6], z_min: 0.5, z_max: 1.4}
  - {type: table, name: bench, center: [4.6, 0.9], size: [1.0, 0.35], height: 0.45, leg: 0.04}

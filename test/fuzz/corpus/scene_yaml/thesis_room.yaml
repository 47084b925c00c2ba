# The office of the thesis's sweep experiment (sec. 3.1.6, fig. 3.10). The robot starts at the origin looking
# at the door (+x). Two chairs stand one behind the other, offset so that a path between them leads to the
# door; desks with monitors stand against the left and right walls; a bookcase is next to the door and a
# coat hangs on the other side of it (an overhang the laser at 0.3 m passes under).
name: thesis_room
description: office with two chairs, two desks with monitors, a bookcase and a hanging coat
objects:
  - {type: wall, name: back_wall,  from: [-0.8, -2.4], to: [-0.8, 2.4]}
  - {type: wall, name: left_wall,  from: [-0.8, 2.4],  to: [4.6, 2.4]}
  - {type: wall, name: right_wall, from: [-0.8, -2.4], to: [4.6, -2.4]}
  - {type: wall, name: front_wall_left,  from: [4.6, 0.45],  to: [4.6, 2.4]}
  - {type: wall, name: front_wall_right, from: [4.6, -2.4], to: [4.6, -0.45]}
  - {type: box, name: door_lintel, center: [4.6, 0.0], size: [0.1, 0.9, 0.5], z: 2.0}  # above the door opening
  - {type: chair, name: near_chair, center: [1.6, 0.62], yaw_deg: 180}
  - {type: chair, name: far_chair,  center: [2.9, -0.62], yaw_deg: 180}
  - {type: table, name: left_desk,  center: [1.9, 1.98], size: [1.4, 0.7]}
  - {type: box,   name: left_monitor, center: [1.9, 2.15], size: [0.06, 0.5, 0.38], z: 0.75, yaw_deg: 90, material: dark}
  - {type: table, name: right_desk, center: [1.9, -1.98], size: [1.4, 0.7]}
  - {type: box,   name: right_monitor, center: [1.9, -2.15], size: [0.06, 0.5, 0.38], z: 0.75, yaw_deg: 90}
  - {type: shelf, name: bookcase, center: [4.38, -1.0], size: [0.4, 0.9, 1.9], boards: 5, yaw_deg: 180}
  - {type: hanging, name: coat, center: [4.45, 1.0], size: [0.25, 0.55], z_min: 0.55, z_max: 1.65}

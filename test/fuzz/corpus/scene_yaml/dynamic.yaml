# A person walks across the robot's path, back and forth between the two side walls of a hall, while a
# second one walks slowly along the far wall.
name: dynamic
description: people crossing the robot's path
objects:
  - {type: wall, name: left_wall,  from: [-1.0, 2.5], to: [8.0, 2.5]}
  - {type: wall, name: right_wall, from: [-1.0, -2.5], to: [8.0, -2.5]}
  - {type: wall, name: end_wall,   from: [8.0, -2.5], to: [8.0, 2.5]}
  - {type: wall, name: back_wall,  from: [-1.0, -2.5], to: [-1.0, 2.5]}
  - {type: person, name: crossing_person,
     motion: {waypoints: [[2.5, 2.0], [2.5, -2.0]], speed: 0.9, mode: back_and_forth}}
  - {type: person, name: strolling_person, radius: 0.2,
     motion: {waypoints: [[6.5, -1.8], [6.5, 1.8]], speed: 0.4, mode: back_and_forth, start_time: 1.0}}
  - {type: box, name: crate, center: [5.0, -1.5], size: [0.6, 0.6, 0.5]}

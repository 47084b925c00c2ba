# An empty hall 13 m long and 5 m wide: nothing but the walls, for measurements where anything else in the way
# would count (scripts/measure_stop_latency.py puts its own blocker into the depth frames).
name: empty_hall
description: an empty hall
objects:
  - {type: wall, name: left_wall,  from: [-1.0, 2.5], to: [12.0, 2.5]}
  - {type: wall, name: right_wall, from: [-1.0, -2.5], to: [12.0, -2.5]}
  - {type: wall, name: end_wall,   from: [12.0, -2.5], to: [12.0, 2.5]}
  - {type: wall, name: back_wall,  from: [-1.0, -2.5], to: [-1.0, 2.5]}

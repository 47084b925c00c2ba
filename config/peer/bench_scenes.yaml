# make bench-peer (scripts/bench_peer.py): each system drives the same scenes to the same goals in
# launch/simulator.launch, one goal per simulator start, through the move_base action. A goal succeeds when it
# ends SUCCEEDED within time_limit s of simulated time and the simulator reported no contact during it.
time_limit: 60.0        # s of simulated time per goal
settle_time: 3.0        # s of simulated time after the action server is up, before the goal (and its phase)
ground_truth_rate: 20.0 # Hz of the simulator's true obstacles, for the closest approach
robot_radius: 0.25      # m: the closest approach is the gap between this disc and the true obstacles
systems:                # name: [package, launch file, args...] started beside the simulator
  dpn:
    label: depth_polygon_nav
    launch: [depth_polygon_nav, pipeline.launch, "avoidance:=true"]
    main_node: dpn_manager
  move_base:
    label: move_base
    launch: [depth_polygon_nav, move_base.launch]  # config/peer/move_base.launch (roslaunch finds it in the package)
    main_node: move_base
# scene: config/scenes/<scene>.yaml; goal: [x, y, yaw] in map; phases: s of simulated time waited after
# settle_time before the goal is sent, one run each (the dynamic scene's walker crosses x = 2.5 m every 4.45 s,
# back and forth: 8.9 s a period); repeat: runs of each phase.
runs:
  - {scene: thesis_room, goal: [3.5, 0.9, 1.5708], repeat: 2}
  - {scene: laser_blind, goal: [4.2, 0.2, 0.0], repeat: 2}
  - {scene: corridor, goal: [11.0, 0.0, 0.0], repeat: 2}
  - {scene: dynamic, goal: [4.5, 0.5, 0.0], phases: [0.0, 1.1, 2.2, 3.3, 4.5, 5.6, 6.7, 7.8]}

# diagnostic_aggregator analyzers for the pipeline (pipeline.launch starts the aggregator with these).
# Every nodelet publishes one status "<nodelet name>: status" on /diagnostics; they are grouped by stage
# on /diagnostics_agg (rqt_robot_monitor, or `rosrun rosdiagnostic` / /usr/bin/rosdiagnostic).
pub_rate: 1.0
analyzers:
  depth_polygon_nav:
    type: diagnostic_aggregator/AnalyzerGroup
    path: Depth polygon nav
    analyzers:
      perception:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Perception
        contains: ['head_tf', 'depth_to_points']
      world:
        type: diagnostic_aggregator/GenericAnalyzer
        path: World model
        contains: ['world_model', 'polygonizer']
      planning:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Planning and driving
        contains: ['planner', 'avoidance']
      grid:
        type: diagnostic_aggregator/GenericAnalyzer
        path: Grid fusion
        contains: ['grid_fusion']

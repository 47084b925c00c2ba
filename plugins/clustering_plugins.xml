<library path="lib/libdepth_polygon_nav_plugins">
  <class name="depth_polygon_nav/DbscanClustering" type="depth_polygon_nav::DbscanClustering"
         base_class_type="depth_polygon_nav::ClusteringStrategy">
    <description>Exact DBSCAN with a grid index (thesis 3.1.4). Parameters: eps [m] (0 = estimate by eq. 3.16),
      min_points (N_min, default 10), min_eps [m] (floor of the estimate, default 0.001).</description>
  </class>
  <class name="depth_polygon_nav/KMeansClustering" type="depth_polygon_nav::KMeansClustering"
         base_class_type="depth_polygon_nav::ClusteringStrategy">
    <description>k-means with k-means++ seeding. Parameters: k (default 8), seed (default 1),
      max_iterations (default 100).</description>
  </class>
  <class name="depth_polygon_nav/EuclideanClustering" type="depth_polygon_nav::EuclideanClustering"
         base_class_type="depth_polygon_nav::ClusteringStrategy">
    <description>PCL EuclideanClusterExtraction (kd-tree). Parameters: tolerance [m] (default 0.05),
      min_cluster_size (default 1), max_cluster_size (default 1e9).</description>
  </class>
  <class name="depth_polygon_nav/AffinityPropagationClustering" type="depth_polygon_nav::AffinityPropagationClustering"
         base_class_type="depth_polygon_nav::ClusteringStrategy">
    <description>Affinity propagation for small sets; refuses more than max_points (default 400) points.
      Parameters: max_points, damping (default 0.9), max_iterations (200), convergence_iterations (15),
      preference (default: median similarity).</description>
  </class>
</library>

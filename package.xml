<?xml version="1.0"?>
<package format="3">
  <name>depth_polygon_nav</name>
  <version>0.1.0</version>
  <description>
    Obstacle avoidance from a depth camera: depth images become 2D obstacle points in the world frame,
    a polygon model of the world, and short safe paths of line segments and circular arcs around it.
  </description>
  <maintainer email="maintainers@depth-polygon-nav.org">depth_polygon_nav maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>image_transport</depend>
  <depend>rosgraph_msgs</depend>
  <depend>message_filters</depend>
  <depend>rosbag</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <depend>camera_info_manager</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>eigen</depend>
  <depend>libpcl-all-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>cgal</depend>
  <depend>ompl</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>
  <depend>libfreenect</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>diagnostic_aggregator</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>depth_image_proc</test_depend>
  <test_depend>laser_geometry</test_depend>
  <test_depend>image_geometry</test_depend>
  <test_depend>pcl_conversions</test_depend>
  <test_depend>urdf</test_depend>
  <test_depend>kdl_parser</test_depend>

  <export>
    <nodelet plugin="${prefix}/plugins/nodelet_plugins.xml"/>
    <image_transport plugin="${prefix}/plugins/image_transport_plugins.xml"/>
    <depth_polygon_nav plugin="${prefix}/plugins/clustering_plugins.xml"/>
    <depth_polygon_nav plugin="${prefix}/plugins/hull_plugins.xml"/>
    <depth_polygon_nav plugin="${prefix}/plugins/planner_plugins.xml"/>
  </export>
</package>

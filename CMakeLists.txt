cmake_minimum_required(VERSION 3.16)
project(depth_polygon_nav)

# CGAL warns without a build type; a user's explicit choice wins.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(DPN_WARNINGS -Wall -Wextra -Wpedantic)

set(DPN_CATKIN_COMPONENTS
  roscpp rospy nodelet pluginlib std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs
  tf2 tf2_ros tf2_eigen tf2_msgs tf2_geometry_msgs image_transport message_filters rosbag
  dynamic_reconfigure rosgraph_msgs diagnostic_updater diagnostic_msgs camera_info_manager actionlib
  actionlib_msgs move_base_msgs)
find_package(catkin REQUIRED COMPONENTS ${DPN_CATKIN_COMPONENTS} message_generation)

find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(PCL REQUIRED COMPONENTS common filters segmentation search kdtree surface)
find_package(CGAL REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FREENECT REQUIRED libfreenect)

# Messages and services: every file in msg/ and srv/ is part of the interface.
add_message_files(DIRECTORY msg)
add_service_files(DIRECTORY srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs nav_msgs visualization_msgs)

# Live parameters: every cfg/<Name>.cfg becomes <Name>Config.h (dynamic_reconfigure).
file(GLOB DPN_CFG_FILES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/cfg/*.cfg)
set(DPN_GENCFG_TARGET)
if(DPN_CFG_FILES)
  generate_dynamic_reconfigure_options(${DPN_CFG_FILES})
  set(DPN_GENCFG_TARGET ${PROJECT_NAME}_gencfg)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES depth_polygon_nav_core depth_polygon_nav_io depth_polygon_nav_sim depth_polygon_nav_ros
    depth_polygon_nav_freenect depth_polygon_nav_nodelets
  CATKIN_DEPENDS ${DPN_CATKIN_COMPONENTS} message_runtime
  DEPENDS EIGEN3)

if(CMAKE_CXX_COMPILER_LAUNCHER STREQUAL "" OR NOT DEFINED CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  endif()
endif()

# ---------------------------------------------------------------------------------------------------
# Core: ROS-free algorithms, one folder per stage (src/<stage>/ mirrors include/depth_polygon_nav/<stage>/).
# No core, io or sim target sees catkin's include directories; Debian's ROS headers are in /usr/include
# anyway, so test_ros_free_core is what keeps ROS out of them.
set(DPN_CORE_STAGES common perception world clustering hull polygon planning tracking avoidance grid)
set(DPN_CORE_SOURCES)
foreach(stage ${DPN_CORE_STAGES})
  file(GLOB stage_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${stage}/*.cpp)
  list(APPEND DPN_CORE_SOURCES ${stage_sources})
endforeach()
add_library(depth_polygon_nav_core ${DPN_CORE_SOURCES})
target_include_directories(depth_polygon_nav_core PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${EIGEN3_INCLUDE_DIR})
target_include_directories(depth_polygon_nav_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS}
  ${OMPL_INCLUDE_DIRS})
target_compile_definitions(depth_polygon_nav_core PUBLIC ${PCL_DEFINITIONS})
target_compile_options(depth_polygon_nav_core PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_core PUBLIC
  ${OpenCV_LIBS} ${PCL_LIBRARIES} CGAL::CGAL ${OMPL_LIBRARIES})

# I/O: files the tools read and write (JSON, YAML, images). Still ROS-free.
file(GLOB DPN_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.cpp)
add_library(depth_polygon_nav_io ${DPN_IO_SOURCES})
target_compile_options(depth_polygon_nav_io PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_io PUBLIC depth_polygon_nav_core yaml-cpp nlohmann_json::nlohmann_json)

# Simulation and evaluation only (simulator, random worlds, synthetic scenes, IoU scoring, scene YAML):
# ROS-free, and linked by the tools, tests, benchmarks and the simulator node, never by the nodelets.
file(GLOB DPN_SIM_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sim/*.cpp)
add_library(depth_polygon_nav_sim ${DPN_SIM_SOURCES})
target_compile_options(depth_polygon_nav_sim PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_sim PUBLIC depth_polygon_nav_io)

# Everything below sees catkin, through this target only.
add_library(dpn_catkin INTERFACE)
target_include_directories(dpn_catkin SYSTEM INTERFACE ${catkin_INCLUDE_DIRS})
target_link_libraries(dpn_catkin INTERFACE ${catkin_LIBRARIES})

# ROS layer: conversions, parameters, strategy loading, one ROS wrapper class per stage.
file(GLOB DPN_ROS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ros/*.cpp)
add_library(depth_polygon_nav_ros ${DPN_ROS_SOURCES})
target_compile_options(depth_polygon_nav_ros PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_ros PUBLIC depth_polygon_nav_io dpn_catkin)
add_dependencies(depth_polygon_nav_ros ${PROJECT_NAME}_generate_messages_cpp ${DPN_GENCFG_TARGET})

# The simulator's messages and bags (dpn simulate, scene_simulator, tests).
file(GLOB DPN_SIM_ROS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/sim_ros/*.cpp)
add_library(depth_polygon_nav_sim_ros ${DPN_SIM_ROS_SOURCES})
target_compile_options(depth_polygon_nav_sim_ros PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_sim_ros PUBLIC depth_polygon_nav_ros depth_polygon_nav_sim)

# The Kinect driver: the only target that links libfreenect (src/ros/freenect/, outside the ROS layer's glob),
# so that `fakenect DIR ...` can put its stand-in library under it alone.
file(GLOB DPN_FREENECT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/ros/freenect/*.cpp)
add_library(depth_polygon_nav_freenect ${DPN_FREENECT_SOURCES})
target_compile_options(depth_polygon_nav_freenect PRIVATE ${DPN_WARNINGS})
target_include_directories(depth_polygon_nav_freenect SYSTEM PRIVATE ${FREENECT_INCLUDE_DIRS})
target_link_libraries(depth_polygon_nav_freenect PUBLIC depth_polygon_nav_ros PRIVATE ${FREENECT_LINK_LIBRARIES})

file(GLOB DPN_NODELET_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/nodelets/*.cpp)
add_library(depth_polygon_nav_nodelets ${DPN_NODELET_SOURCES})
target_compile_options(depth_polygon_nav_nodelets PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_nodelets PUBLIC depth_polygon_nav_ros depth_polygon_nav_freenect)

# Plugins: only PLUGINLIB_EXPORT_CLASS lines; the strategies themselves live in the core.
# image_transport's plugins are a library of their own: image_transport loads it into every subscriber.
file(GLOB DPN_PLUGIN_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plugins/*.cpp)
list(FILTER DPN_PLUGIN_SOURCES EXCLUDE REGEX "/register_image_transport\\.cpp$")
add_library(depth_polygon_nav_plugins ${DPN_PLUGIN_SOURCES})
target_compile_options(depth_polygon_nav_plugins PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_plugins PUBLIC depth_polygon_nav_core dpn_catkin)
add_library(depth_polygon_nav_image_transport ${PROJECT_SOURCE_DIR}/plugins/register_image_transport.cpp)
target_compile_options(depth_polygon_nav_image_transport PRIVATE ${DPN_WARNINGS})
target_link_libraries(depth_polygon_nav_image_transport PUBLIC depth_polygon_nav_ros)

# dpn command-line tool: one file per subcommand, each registers itself.
file(GLOB DPN_TOOL_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/tools/*.cpp)
add_executable(dpn ${DPN_TOOL_SOURCES})
target_compile_options(dpn PRIVATE ${DPN_WARNINGS})
target_link_libraries(dpn depth_polygon_nav_sim_ros)

# Plain executables (nodes that are not nodelets, e.g. the simulator): src/nodes/<name>.cpp.
file(GLOB DPN_NODE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/nodes/*.cpp)
foreach(src ${DPN_NODE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${DPN_WARNINGS})
  target_link_libraries(${name} depth_polygon_nav_sim_ros)
  list(APPEND DPN_NODE_TARGETS ${name})
endforeach()

file(GLOB DPN_PY_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*.py)
catkin_install_python(PROGRAMS "${DPN_PY_SCRIPTS}" DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(TARGETS depth_polygon_nav_core depth_polygon_nav_io depth_polygon_nav_sim depth_polygon_nav_ros
  depth_polygon_nav_freenect depth_polygon_nav_sim_ros depth_polygon_nav_nodelets depth_polygon_nav_plugins
  depth_polygon_nav_image_transport dpn ${DPN_NODE_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch rviz config plugins urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
  FILES_MATCHING PATTERN "*.launch" PATTERN "*.rviz" PATTERN "*.yaml" PATTERN "*.xml" PATTERN "*.urdf")

# ---------------------------------------------------------------------------------------------------
# Tests: test/unit/test_<name>.cpp are gtests; test/rostest/*.test are rostests.
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)

  # Benchmarks (make bench): bench/bench_<name>.cpp, Google Benchmark, each case next to the ROS chain users
  # compose today (depth_image_proc, laser_geometry, pcl_conversions, image_geometry: test dependencies only).
  find_package(benchmark QUIET)
  set(DPN_ANCHOR_INCLUDE_DIRS)
  set(DPN_ANCHOR_LIBRARIES)
  foreach(anchor laser_geometry image_geometry pcl_conversions depth_image_proc)
    find_package(${anchor} REQUIRED)
    list(APPEND DPN_ANCHOR_INCLUDE_DIRS ${${anchor}_INCLUDE_DIRS})
    list(APPEND DPN_ANCHOR_LIBRARIES ${${anchor}_LIBRARIES})
  endforeach()
  if(benchmark_FOUND)
    file(GLOB DPN_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/bench_*.cpp)
    foreach(src ${DPN_BENCH_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} EXCLUDE_FROM_ALL ${src})
      target_compile_options(${name} PRIVATE ${DPN_WARNINGS})
      target_include_directories(${name} SYSTEM PRIVATE ${DPN_ANCHOR_INCLUDE_DIRS})
      target_link_libraries(${name} depth_polygon_nav_sim_ros benchmark::benchmark ${DPN_ANCHOR_LIBRARIES})
      # The data they read (scenes, recorded frames): __FILE__ is relative under ccache's base_dir.
      target_compile_definitions(${name} PRIVATE DPN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      list(APPEND DPN_BENCH_TARGETS ${name})
    endforeach()
    if(DPN_BENCH_TARGETS)
      add_custom_target(dpn_benchmarks DEPENDS ${DPN_BENCH_TARGETS})
    endif()
  endif()
  file(GLOB DPN_UNIT_TESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/unit/test_*.cpp)
  foreach(src ${DPN_UNIT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    catkin_add_gtest(${name} ${src} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/test)
    target_compile_options(${name} PRIVATE ${DPN_WARNINGS})
    # A test file may define its own main (e.g. to init ROS); otherwise gtest_main provides one.
    file(STRINGS ${src} has_main REGEX "^int main\\(")
    target_link_libraries(${name} depth_polygon_nav_sim_ros)
    if(NOT has_main)
      target_link_libraries(${name} ${GTEST_MAIN_LIBRARIES})
    endif()
    add_dependencies(${name} depth_polygon_nav_plugins depth_polygon_nav_image_transport depth_polygon_nav_nodelets dpn)
    # Tests of the command-line tool run the real binary.
    target_compile_definitions(${name} PRIVATE DPN_TOOL="$<TARGET_FILE:dpn>"
      DPN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()

  # The URDF is checked with the parsers robot_state_publisher uses; only this test needs them.
  find_package(urdf REQUIRED)
  find_package(kdl_parser REQUIRED)
  target_include_directories(test_urdf_chain SYSTEM PRIVATE ${urdf_INCLUDE_DIRS} ${kdl_parser_INCLUDE_DIRS})
  target_link_libraries(test_urdf_chain ${urdf_LIBRARIES} ${kdl_parser_LIBRARIES})

  # C++ helpers used by rostests: test/rostest/<name>_node.cpp.
  file(GLOB DPN_ROSTEST_NODES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/rostest/*_node.cpp)
  foreach(src ${DPN_ROSTEST_NODES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} depth_polygon_nav_sim_ros ${GTEST_LIBRARIES})
    target_include_directories(${name} SYSTEM PRIVATE ${GTEST_INCLUDE_DIRS})
    list(APPEND DPN_ROSTEST_NODE_TARGETS ${name})
  endforeach()

  # Every launch file resolves: its packages, node types, included files and args (record/replay need bag:=).
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES IGNORE_UNSET_ARGS)

  set(DPN_ROSTEST_DEPENDENCIES depth_polygon_nav_nodelets depth_polygon_nav_plugins depth_polygon_nav_image_transport
    dpn ${DPN_ROSTEST_NODE_TARGETS} ${DPN_NODE_TARGETS})
  file(GLOB DPN_ROSTESTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/rostest/*.test)
  list(REMOVE_ITEM DPN_ROSTESTS ${PROJECT_SOURCE_DIR}/test/rostest/scene_drive.test)
  foreach(t ${DPN_ROSTESTS})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${t})
    add_rostest(${rel} DEPENDENCIES ${DPN_ROSTEST_DEPENDENCIES})
  endforeach()
  # Scenes driven with the launch files' defaults (scene_drive.test; make drive-soak drives every scene longer).
  foreach(scene thesis_room corridor)
    add_rostest(test/rostest/scene_drive.test ARGS scene:=${scene} DEPENDENCIES ${DPN_ROSTEST_DEPENDENCIES})
  endforeach()
endif()

# ---------------------------------------------------------------------------------------------------
# Fuzzing and sanitizers (make fuzz, make test-sanitize; test/fuzz/README.md).
# DPN_SANITIZE: every target of this package with AddressSanitizer + UndefinedBehaviorSanitizer. Set here, at the
# end, because CMake applies a directory's CMAKE_<LANG>_FLAGS as they are when the directory is done.
# DPN_FUZZ: the libFuzzer targets of test/fuzz/, a CMake project of its own built with clang++ (make fuzz
# configures it directly; this option builds it as part of the package, in <build>/fuzz).
option(DPN_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(DPN_FUZZ "Build the libFuzzer targets of test/fuzz/ (clang)" OFF)
if(DPN_SANITIZE)
  set(DPN_SANITIZE_FLAGS "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
  # GCC's flow analysis under the sanitizers' instrumentation warns of uninitialized reads that are not there
  # (Eigen and std::optional members); the warning stays on in the ordinary build.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    string(APPEND DPN_SANITIZE_FLAGS " -Wno-maybe-uninitialized")
  endif()
  string(APPEND CMAKE_C_FLAGS " ${DPN_SANITIZE_FLAGS}")
  string(APPEND CMAKE_CXX_FLAGS " ${DPN_SANITIZE_FLAGS}")
  # Debian's GCC links --as-needed except with -fsanitize: without it every library of catkin_LIBRARIES is loaded,
  # liborocos-kdl (tf2_geometry_msgs's) among them, whose copies of Eigen's templates then stand in for OMPL's own
  # (BIT*'s informed sampler crashed in one). --as-needed links what the ordinary build links.
  foreach(kind EXE SHARED MODULE)
    string(APPEND CMAKE_${kind}_LINKER_FLAGS " -fsanitize=address,undefined -Wl,--as-needed")
  endforeach()
endif()
if(DPN_FUZZ)
  include(ExternalProject)
  ExternalProject_Add(dpn_fuzz SOURCE_DIR ${PROJECT_SOURCE_DIR}/test/fuzz BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/fuzz
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCMAKE_BUILD_TYPE=RelWithDebInfo
    BUILD_ALWAYS ON INSTALL_COMMAND "")
endif()
# The committed fuzz corpus as a regression test of make test: test_fuzz_corpus runs every harness's entry
# function (compiled as an ordinary function here) over test/fuzz/corpus/<target>/.
if(TARGET test_fuzz_corpus)
  file(GLOB DPN_FUZZ_HARNESSES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/fuzz/fuzz_*.cpp)
  set(DPN_FUZZ_LIST "")
  foreach(src ${DPN_FUZZ_HARNESSES})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "^fuzz_" "" name ${name})
    set_source_files_properties(${src} PROPERTIES COMPILE_DEFINITIONS "LLVMFuzzerTestOneInput=dpnFuzz_${name}")
    string(APPEND DPN_FUZZ_LIST "DPN_FUZZ_TARGET(${name})\n")
  endforeach()
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/dpn_fuzz_targets.inc CONTENT "${DPN_FUZZ_LIST}")
  target_sources(test_fuzz_corpus PRIVATE ${DPN_FUZZ_HARNESSES})
  target_include_directories(test_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/test/fuzz)
  target_compile_definitions(test_fuzz_corpus PRIVATE DPN_FUZZ_REGRESSION
    DPN_FUZZ_TARGETS_INC="${CMAKE_CURRENT_BINARY_DIR}/dpn_fuzz_targets.inc"
    DPN_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/test/fuzz/corpus")
endif()

# libFuzzer targets (make fuzz): a project of its own, built with clang++, that compiles the ROS-free core, io
# and sim sources of the package with AddressSanitizer + UndefinedBehaviorSanitizer and links one executable per
# test/fuzz/fuzz_<target>.cpp. No catkin: these libraries do not need ROS.
cmake_minimum_required(VERSION 3.16)
project(depth_polygon_nav_fuzz C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang++ (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()
get_filename_component(DPN_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(PCL REQUIRED COMPONENTS common filters segmentation search kdtree surface)
find_package(CGAL REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)

# Undefined behaviour stops the run like a memory error does, so libFuzzer records it as a crash.
set(DPN_SANITIZERS address,undefined)
set(DPN_SANITIZER_OPTIONS -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

set(DPN_FUZZ_SOURCES)
foreach(dir common perception world clustering hull polygon planning avoidance grid io sim)
  file(GLOB dir_sources CONFIGURE_DEPENDS ${DPN_ROOT}/src/${dir}/*.cpp)
  list(APPEND DPN_FUZZ_SOURCES ${dir_sources})
endforeach()
add_library(dpn_fuzz_libs STATIC ${DPN_FUZZ_SOURCES})
target_include_directories(dpn_fuzz_libs PUBLIC ${DPN_ROOT}/include ${EIGEN3_INCLUDE_DIR})
target_include_directories(dpn_fuzz_libs SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
target_compile_definitions(dpn_fuzz_libs PUBLIC ${PCL_DEFINITIONS})
target_compile_options(dpn_fuzz_libs PUBLIC -fsanitize=fuzzer-no-link,${DPN_SANITIZERS} ${DPN_SANITIZER_OPTIONS})
target_link_libraries(dpn_fuzz_libs PUBLIC ${OpenCV_LIBS} ${PCL_LIBRARIES} CGAL::CGAL ${OMPL_LIBRARIES} yaml-cpp
  nlohmann_json::nlohmann_json)

file(GLOB DPN_FUZZ_HARNESSES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
foreach(src ${DPN_FUZZ_HARNESSES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic -fsanitize=fuzzer,${DPN_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${DPN_SANITIZERS})
  target_link_libraries(${name} dpn_fuzz_libs)
endforeach()

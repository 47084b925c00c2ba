// Messages <-> the grid fusion's core types (core/grid/).
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Header.h>

#include <Eigen/Geometry>
#include <vector>

#include "depth_polygon_nav/grid/planar_scan.hpp"
#include "depth_polygon_nav/grid/rolling_grid.hpp"

namespace depth_polygon_nav::ros_conv {

/// Geometry and ranges of a LaserScan (intensities dropped). Throws InputError when the angles are not
/// finite, span more than a turn, or do not match the number of ranges (within a beam), or for more than
/// 100000 ranges; PlanarScan::validate() (ranges) is left to the caller.
PlanarScan fromMsg(const sensor_msgs::LaserScan& msg);
/// A LaserScan with `scan`'s geometry and ranges; angle_max is the last beam's angle, no intensities.
sensor_msgs::LaserScan toMsg(const PlanarScan& scan, const std_msgs::Header& header, double scan_time = 0.0);

/// The scan plane of a sensor frame given in the world: its origin, the world bearing of its x axis and
/// whether it points its z axis down.
ScanPose toScanPose(const Eigen::Isometry3d& world_T_sensor);

/// Row-major cell states (-1/0/100) over `window` as an OccupancyGrid whose origin is the window's corner.
void toMsg(const GridWindow& window, const std::vector<int8_t>& states, const std_msgs::Header& header,
           nav_msgs::OccupancyGrid& out);

}  // namespace depth_polygon_nav::ros_conv

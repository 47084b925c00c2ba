// The only place that turns messages into core types and back.
#pragma once

#include <geometry_msgs/Transform.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include <Eigen/Geometry>

#include "depth_polygon_nav/core/geometry.hpp"
#include "depth_polygon_nav/ObstaclePolygonArray.h"

namespace depth_polygon_nav::ros_conv {

/// 2D points as an unorganized x/y/z float cloud (z = `z`), in the header's frame.
sensor_msgs::PointCloud2 toCloud(const Points2& points, const std_msgs::Header& header, float z = 0.0f);
/// Reads x and y of a cloud with float x/y fields; NaN points are dropped. Throws std::invalid_argument
/// when the cloud has no x or y field.
Points2 fromCloud(const sensor_msgs::PointCloud2& cloud);

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& t);

ObstaclePolygonArray toMsg(const Polygons& polygons, const std_msgs::Header& header);
Polygons fromMsg(const ObstaclePolygonArray& msg);

}  // namespace depth_polygon_nav::ros_conv

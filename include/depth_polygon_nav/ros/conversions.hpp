// The only place that turns messages into core types and back.
#pragma once

#include <geometry_msgs/Transform.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include <Eigen/Geometry>
#include <string>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"

namespace depth_polygon_nav::ros_conv {

/// 2D points as an unorganized x/y/z float cloud (z = `z`), in the header's frame.
sensor_msgs::PointCloud2 toCloud(const Points2& points, const std_msgs::Header& header, float z = 0.0f);
/// Reads x and y of a cloud with float x/y fields; NaN points are dropped. Throws InputError
/// when the cloud has no x or y field.
Points2 fromCloud(const sensor_msgs::PointCloud2& cloud);

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& t);

/// A CameraInfo of the intrinsics (no distortion = five zero plumb_bob coefficients), unrectified.
sensor_msgs::CameraInfo toCameraInfo(const CameraModel& camera, const std::string& frame, const ros::Time& stamp);
/// Intrinsics from K, D and the size; validate() is left to the caller.
CameraModel toCameraModel(const sensor_msgs::CameraInfo& info);
/// A view into a 16UC1/mono16 (mm) or 32FC1 (m) image without copying. Throws InputError naming the
/// encoding for anything else, for a foreign byte order, or when the data is shorter than step x height.
DepthView toDepthView(const sensor_msgs::Image& image);

ObstaclePolygonArray toMsg(const Polygons& polygons, const std_msgs::Header& header);
Polygons fromMsg(const ObstaclePolygonArray& msg);

ViewFootprintStamped toMsg(const ViewFootprint& footprint, const std_msgs::Header& header);
/// Limits of a footprint message: no depth camera sees farther, and more bearings than this are no image.
constexpr double kMaxFootprintRange = 100.0;  // m
constexpr size_t kMaxFootprintBearings = 65536;
/// Throws InputError when the arrays differ in length, the bearings do not increase or leave [-pi, pi],
/// the apex is not finite, a near range is negative or NaN, or a far range is not in [0, kMaxFootprintRange].
ViewFootprint fromMsg(const ViewFootprintStamped& msg);

}  // namespace depth_polygon_nav::ros_conv

#include "depth_polygon_nav/ros/conversions.hpp"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <stdexcept>

namespace depth_polygon_nav::ros_conv {

sensor_msgs::PointCloud2 toCloud(const Points2& points, const std_msgs::Header& header, float z) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  sensor_msgs::PointCloud2Modifier mod(cloud);
  mod.setPointCloud2FieldsByString(1, "xyz");
  mod.resize(points.size());
  cloud.height = 1;
  cloud.width = static_cast<uint32_t>(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), zz(cloud, "z");
  for (const auto& p : points) {
    *x = static_cast<float>(p.x());
    *y = static_cast<float>(p.y());
    *zz = z;
    ++x;
    ++y;
    ++zz;
  }
  return cloud;
}

Points2 fromCloud(const sensor_msgs::PointCloud2& cloud) {
  bool has_x = false, has_y = false;
  for (const auto& f : cloud.fields) {
    has_x |= f.name == "x" && f.datatype == sensor_msgs::PointField::FLOAT32;
    has_y |= f.name == "y" && f.datatype == sensor_msgs::PointField::FLOAT32;
  }
  if (!has_x || !has_y) throw std::invalid_argument("point cloud has no float32 x and y fields");
  Points2 out;
  out.reserve(static_cast<size_t>(cloud.width) * cloud.height);
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), y(cloud, "y");
  for (; x != x.end(); ++x, ++y)
    if (std::isfinite(*x) && std::isfinite(*y)) out.emplace_back(*x, *y);
  return out;
}

Eigen::Isometry3d toEigen(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  out.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized()
                     .toRotationMatrix();
  return out;
}

ObstaclePolygonArray toMsg(const Polygons& polygons, const std_msgs::Header& header) {
  ObstaclePolygonArray msg;
  msg.header = header;
  msg.polygons.reserve(polygons.size());
  for (const auto& poly : polygons) {
    ObstaclePolygon p;
    p.id = static_cast<uint32_t>(poly.id < 0 ? 0 : poly.id);
    for (const auto& v : poly.vertices) {
      geometry_msgs::Point32 q;
      q.x = static_cast<float>(v.x());
      q.y = static_cast<float>(v.y());
      p.polygon.points.push_back(q);
    }
    msg.polygons.push_back(std::move(p));
  }
  return msg;
}

Polygons fromMsg(const ObstaclePolygonArray& msg) {
  Polygons out;
  out.reserve(msg.polygons.size());
  for (const auto& p : msg.polygons) {
    Polygon poly;
    poly.id = static_cast<int>(p.id);
    for (const auto& q : p.polygon.points) poly.vertices.emplace_back(q.x, q.y);
    out.push_back(std::move(poly));
  }
  return out;
}

}  // namespace depth_polygon_nav::ros_conv

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/common/errors.hpp"

#include <sensor_msgs/image_encodings.h>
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
  if (points.empty()) return cloud;  // an iterator over no data would bind a reference to its null begin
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
  if (!has_x || !has_y) throw InputError("point cloud has no float32 x and y fields");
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
  out.linear() =
      Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  return out;
}

sensor_msgs::CameraInfo toCameraInfo(const CameraModel& c, const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = frame;
  info.width = static_cast<uint32_t>(c.width);
  info.height = static_cast<uint32_t>(c.height);
  info.distortion_model = c.distortion_model.empty() ? "plumb_bob" : c.distortion_model;
  info.D = c.D.empty() ? std::vector<double>(5, 0.0) : c.D;
  info.K = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  return info;
}

CameraModel toCameraModel(const sensor_msgs::CameraInfo& info) {
  CameraModel c;
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  c.fx = info.K[0];
  c.cx = info.K[2];
  c.fy = info.K[4];
  c.cy = info.K[5];
  c.distortion_model = info.distortion_model.empty() ? "plumb_bob" : info.distortion_model;
  c.D = info.D;
  return c;
}

DepthView toDepthView(const sensor_msgs::Image& image) {
  namespace enc = sensor_msgs::image_encodings;
  DepthView v;
  if (image.encoding == enc::TYPE_16UC1 || image.encoding == enc::MONO16) {
    v.encoding = DepthView::Encoding::kMillimetres16U;
  } else if (image.encoding == enc::TYPE_32FC1) {
    v.encoding = DepthView::Encoding::kMetres32F;
  } else {
    throw InputError("unsupported depth encoding '" + image.encoding + "' (expected 16UC1, mono16 or 32FC1)");
  }
  const bool host_big_endian = false;  // x86/ARM hosts of this package are little-endian
  if (static_cast<bool>(image.is_bigendian) != host_big_endian)
    throw InputError("big-endian depth images are not supported");
  if (image.data.size() < static_cast<size_t>(image.step) * image.height)
    throw InputError("depth image data (" + std::to_string(image.data.size()) +
                     " bytes) is shorter than step x height");
  v.width = static_cast<int>(image.width);
  v.height = static_cast<int>(image.height);
  v.step = image.step;
  v.data = image.data.data();
  return v;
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

ViewFootprintStamped toMsg(const ViewFootprint& footprint, const std_msgs::Header& header) {
  ViewFootprintStamped msg;
  msg.header = header;
  msg.apex.x = footprint.apex.x();
  msg.apex.y = footprint.apex.y();
  msg.centre_bearing = footprint.centre_bearing;
  msg.bearings = footprint.bearings;
  msg.near = footprint.near;
  msg.far = footprint.far;
  return msg;
}

ViewFootprint fromMsg(const ViewFootprintStamped& msg) {
  const size_t n = msg.bearings.size();
  if (msg.near.size() != n || msg.far.size() != n) throw InputError("view footprint arrays differ in length");
  if (n > kMaxFootprintBearings)
    throw InputError("view footprint has " + std::to_string(n) + " bearings, more than " +
                     std::to_string(kMaxFootprintBearings));
  if (!(std::isfinite(msg.apex.x) && std::isfinite(msg.apex.y) && std::isfinite(msg.centre_bearing)))
    throw InputError("view footprint apex or centre bearing is not finite");
  for (size_t i = 0; i < n; ++i) {
    if (!(std::abs(msg.bearings[i]) <= M_PI))
      throw InputError("view footprint bearing " + std::to_string(msg.bearings[i]) + " is outside [-pi, pi]");
    if (i > 0 && !(msg.bearings[i] > msg.bearings[i - 1])) throw InputError("view footprint bearings do not increase");
    // near may be inf (the column never reaches the band) and a near beyond far only means nothing seen;
    // far bounds what the world model forgets, so it must be a real range (or 0: nothing seen).
    if (!(msg.near[i] >= 0.0)) throw InputError("view footprint near " + std::to_string(msg.near[i]) + " is not >= 0");
    if (!(msg.far[i] >= 0.0 && msg.far[i] <= kMaxFootprintRange))
      throw InputError("view footprint far " + std::to_string(msg.far[i]) + " is not in [0, " +
                       std::to_string(kMaxFootprintRange) + "] m");
  }
  ViewFootprint fp;
  fp.apex = Point2(msg.apex.x, msg.apex.y);
  fp.centre_bearing = msg.centre_bearing;
  fp.bearings = msg.bearings;
  fp.near = msg.near;
  fp.far = msg.far;
  return fp;
}

}  // namespace depth_polygon_nav::ros_conv

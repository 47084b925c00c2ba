#include "depth_polygon_nav/ros/polygon_markers.hpp"
#include "depth_polygon_nav/ros/marker_helpers.hpp"

#include <cmath>
#include <map>

namespace depth_polygon_nav::ros_conv {

std_msgs::ColorRGBA labelColour(int label) {
  std_msgs::ColorRGBA c;
  c.a = 1.0f;
  if (label < 0) {
    c.r = c.g = c.b = 0.5f;
    return c;
  }
  // HSV with the golden angle between labels, full saturation and value.
  const double h = std::fmod(label * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = 1;
      g = x;
      break;
    case 1:
      r = x;
      g = 1;
      break;
    case 2:
      g = 1;
      b = x;
      break;
    case 3:
      g = x;
      b = 1;
      break;
    case 4:
      r = x;
      b = 1;
      break;
    default:
      r = 1;
      b = x;
      break;
  }
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  return c;
}

namespace {
visualization_msgs::Marker marker(const std_msgs::Header& header, const char* ns, int id, int type) {
  return makeMarker(header, ns, id, type);
}

geometry_msgs::Point toPoint(const Point2& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  return q;
}
}  // namespace

visualization_msgs::MarkerArray polygonMarkers(const Points2& points, const PolygonizerResult& result,
                                               const std_msgs::Header& header, double line_width, double point_size) {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);

  std::map<int, visualization_msgs::Marker> by_label;
  const auto& labels = result.clustering.labels;
  for (size_t i = 0; i < points.size() && i < labels.size(); ++i) {
    if (!isFinite(points[i])) continue;
    const int label = labels[i];
    auto it = by_label.find(label);
    if (it == by_label.end()) {
      auto m =
          marker(header, label < 0 ? "noise" : "clusters", label < 0 ? 0 : label, visualization_msgs::Marker::POINTS);
      m.scale.x = m.scale.y = point_size;
      m.color = labelColour(label);
      it = by_label.emplace(label, std::move(m)).first;
    }
    it->second.points.push_back(toPoint(points[i]));
  }
  for (auto& [label, m] : by_label) out.markers.push_back(std::move(m));

  for (const Polygon& poly : result.polygons) {
    if (poly.vertices.empty()) continue;
    auto m = marker(header, "polygons", poly.id, visualization_msgs::Marker::LINE_STRIP);
    m.scale.x = line_width;
    m.color = labelColour(poly.id);
    for (const auto& v : poly.vertices) m.points.push_back(toPoint(v));
    m.points.push_back(toPoint(poly.vertices.front()));  // close the outline (a 1-vertex polygon: a dot)
    out.markers.push_back(std::move(m));
  }
  return out;
}

}  // namespace depth_polygon_nav::ros_conv

#include "depth_polygon_nav/ros/planner_conversions.hpp"
#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/ros/marker_helpers.hpp"

#include <cmath>
#include <stdexcept>

namespace depth_polygon_nav::ros_conv {

namespace {
geometry_msgs::Point point(const Point2& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  return q;
}
Point2 point(const geometry_msgs::Point& q) { return Point2(q.x, q.y); }

/// The Planner's settings keep max_path_length / path_spacing within kMaxPathSamples; a path that long needs one
/// point more, and every piece may round its share up by one.
Points2 samplePublished(const Path& path, double spacing) {
  return path.sample(spacing, kMaxPathSamples + path.pieces.size() + 1);
}
}  // namespace

LineArcPath toMsg(const Path& path, const std_msgs::Header& header, double length, double clearance) {
  LineArcPath msg;
  msg.header = header;
  msg.length = length;
  msg.clearance = clearance;
  for (const auto& piece : path.pieces) {
    LineArcPiece p;
    if (const auto* s = std::get_if<Segment>(&piece)) {
      p.type = LineArcPiece::LINE;
      p.from = point(s->from);
      p.to = point(s->to);
    } else {
      const auto& a = std::get<Arc>(piece);
      p.type = LineArcPiece::ARC;
      p.from = point(a.from);
      p.to = point(a.to);
      p.center = point(a.center);
      p.radius = a.radius;
      p.ccw = a.ccw;
    }
    msg.pieces.push_back(p);
  }
  return msg;
}

Path fromMsg(const LineArcPath& msg) {
  Path path;
  for (const auto& p : msg.pieces) {
    if (p.type == LineArcPiece::LINE)
      path.pieces.emplace_back(Segment{point(p.from), point(p.to)});
    else if (p.type == LineArcPiece::ARC)
      path.pieces.emplace_back(Arc{point(p.center), p.radius, point(p.from), point(p.to), p.ccw != 0});
    else
      throw InputError("path piece of unknown type " + std::to_string(p.type));
  }
  return path;
}

nav_msgs::Path toNavPath(const Path& path, const std_msgs::Header& header, double spacing) {
  nav_msgs::Path out;
  out.header = header;
  const Points2 pts = samplePublished(path, spacing);
  for (size_t i = 0; i < pts.size(); ++i) {
    const Point2 d = i + 1 < pts.size() ? pts[i + 1] - pts[i] : (i > 0 ? pts[i] - pts[i - 1] : Point2(1, 0));
    const double yaw = std::atan2(d.y(), d.x());
    geometry_msgs::PoseStamped ps;
    ps.header = header;
    ps.pose.position = point(pts[i]);
    ps.pose.orientation.z = std::sin(0.5 * yaw);
    ps.pose.orientation.w = std::cos(0.5 * yaw);
    out.poses.push_back(ps);
  }
  return out;
}

visualization_msgs::MarkerArray plannerMarkers(const PlanResult& result, const std_msgs::Header& header,
                                               double spacing) {
  visualization_msgs::MarkerArray arr;
  visualization_msgs::Marker clear;
  clear.header = header;
  clear.action = visualization_msgs::Marker::DELETEALL;
  arr.markers.push_back(clear);
  auto base = [&](const std::string& ns, int id, int type) {
    visualization_msgs::Marker m = makeMarker(header, ns, id, type);
    m.scale.x = 0.02;
    m.color.a = 1.0;
    return m;
  };
  visualization_msgs::Marker circles = base("grown_circles", 0, visualization_msgs::Marker::LINE_LIST);
  circles.color.r = 0.9f;
  circles.color.g = 0.6f;
  circles.color.a = 0.8f;
  for (const auto& c : result.circles) {
    const int n = 24;
    for (int k = 0; k < n; ++k) {
      const double a0 = 2.0 * M_PI * k / n, a1 = 2.0 * M_PI * (k + 1) / n;
      circles.points.push_back(point(c.center + c.radius * Point2(std::cos(a0), std::sin(a0))));
      circles.points.push_back(point(c.center + c.radius * Point2(std::cos(a1), std::sin(a1))));
    }
  }
  if (!circles.points.empty()) arr.markers.push_back(circles);
  visualization_msgs::Marker graph = base("graph", 0, visualization_msgs::Marker::LINE_LIST);
  graph.scale.x = 0.01;
  graph.color.b = 0.8f;
  graph.color.a = 0.4f;
  for (const auto& s : result.explored) {
    graph.points.push_back(point(s.from));
    graph.points.push_back(point(s.to));
  }
  if (!graph.points.empty()) arr.markers.push_back(graph);
  visualization_msgs::Marker line = base("path", 0, visualization_msgs::Marker::LINE_STRIP);
  line.scale.x = 0.04;
  line.color.g = 0.9f;
  if (!result.path.empty())
    for (const auto& p : samplePublished(result.path, spacing)) line.points.push_back(point(p));
  if (!line.points.empty()) arr.markers.push_back(line);
  return arr;
}

}  // namespace depth_polygon_nav::ros_conv

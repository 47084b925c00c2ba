// rviz markers of the polygonizer's output: one POINTS marker per cluster (ns "clusters", id = label, a
// colour per label), the noise points in grey (ns "noise"), and every polygon as a closed LINE_STRIP
// (ns "polygons", id = polygon id, its cluster's colour). The array starts with a DELETEALL marker so ids
// of a previous, larger result vanish.
#pragma once

#include <std_msgs/ColorRGBA.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "depth_polygon_nav/polygon/polygonizer.hpp"

namespace depth_polygon_nav::ros_conv {

/// A distinct, saturated colour for a cluster label (golden-angle hues); grey for -1.
std_msgs::ColorRGBA labelColour(int label);

/// `points` are the polygonizer's input, in the order its labels refer to.
visualization_msgs::MarkerArray polygonMarkers(const Points2& points, const PolygonizerResult& result,
                                               const std_msgs::Header& header, double line_width = 0.02,
                                               double point_size = 0.02);

}  // namespace depth_polygon_nav::ros_conv

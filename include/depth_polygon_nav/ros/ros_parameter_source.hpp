// ParameterSource over a (private) NodeHandle namespace, so strategies read ~<instance>/<key>.
#pragma once

#include <ros/node_handle.h>

#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

class RosParameterSource : public ParameterSource {
 public:
  explicit RosParameterSource(const ros::NodeHandle& nh) : nh_(nh) {}

  std::optional<double> getDouble(const std::string& key) const override {
    double v;
    if (nh_.getParam(key, v)) return v;
    int i;  // "eps: 1" arrives as an int
    if (nh_.getParam(key, i)) return static_cast<double>(i);
    return std::nullopt;
  }
  std::optional<int> getInt(const std::string& key) const override {
    int v;
    return nh_.getParam(key, v) ? std::optional<int>(v) : std::nullopt;
  }
  std::optional<bool> getBool(const std::string& key) const override {
    bool v;
    return nh_.getParam(key, v) ? std::optional<bool>(v) : std::nullopt;
  }
  std::optional<std::string> getString(const std::string& key) const override {
    std::string v;
    return nh_.getParam(key, v) ? std::optional<std::string>(v) : std::nullopt;
  }

 private:
  ros::NodeHandle nh_;
};

}  // namespace depth_polygon_nav

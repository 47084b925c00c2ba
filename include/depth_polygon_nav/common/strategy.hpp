// Common base of the pluggable strategies (clustering, hull, planner). The pattern follows nav_core:
// protected constructor, virtual destructor, a non-virtual initialize() that calls the virtual onInitialize().
// Strategies are ROS-free; pluginlib loads them by name (see ros/strategy_loader.hpp).
#pragma once

#include <string>

#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

class Strategy {
 public:
  virtual ~Strategy() = default;
  Strategy(const Strategy&) = delete;
  Strategy& operator=(const Strategy&) = delete;

  /// Reads the strategy's own settings; throws ParameterError on a bad value.
  void initialize(const std::string& name, const ParameterSource& params) {
    name_ = name;
    onInitialize(params);
  }
  /// The instance name given to initialize() (also its parameter namespace on the ROS side).
  const std::string& name() const { return name_; }

 protected:
  Strategy() = default;
  virtual void onInitialize(const ParameterSource& params) = 0;

 private:
  std::string name_;
};

}  // namespace depth_polygon_nav

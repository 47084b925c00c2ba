// Live parameters through dynamic_reconfigure, with one policy for every nodelet:
//  - the stage reads its settings only through `XParams::from(ParameterSource)` + `validate()`; the source a
//    change is applied with is the new dynamic_reconfigure values layered over the private parameters, so
//    the same code reads load-time and live values;
//  - a change that fails (ParameterError, or any exception of `apply`) is refused: the server keeps and
//    republishes the old values, and the error is logged naming the parameter;
//  - at load, a value outside the cfg's range is refused like any other bad value (the server would clamp it);
//  - at load, a failure is a parameter error on /diagnostics (the stage does not run) until a good value
//    comes in through dynamic_reconfigure; a load-time value outside the cfg's range is such a failure too
//    (the server would clamp it silently). Live values outside a range are clamped by dynamic_reconfigure
//    before they reach `apply`.
// The cfg defaults only matter for names the parameter server does not have: before the server starts,
// every cfg name that is missing there is seeded with the value the stage would use (`seed`), so a yaml
// file or launch parameter is never overridden by a cfg default.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>
#include <functional>
#include <memory>
#include <string>

#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"

namespace depth_polygon_nav {

/// The values of a dynamic_reconfigure Config message as a ParameterSource (names as in the cfg file).
class ConfigParameterSource : public ParameterSource {
 public:
  explicit ConfigParameterSource(dynamic_reconfigure::Config msg) : msg_(std::move(msg)) {}
  std::optional<double> getDouble(const std::string& key) const override {
    for (const auto& p : msg_.doubles)
      if (p.name == key) return p.value;
    for (const auto& p : msg_.ints)
      if (p.name == key) return static_cast<double>(p.value);
    return std::nullopt;
  }
  std::optional<int> getInt(const std::string& key) const override {
    for (const auto& p : msg_.ints)
      if (p.name == key) return p.value;
    return std::nullopt;
  }
  std::optional<bool> getBool(const std::string& key) const override {
    for (const auto& p : msg_.bools)
      if (p.name == key) return p.value;
    return std::nullopt;
  }
  std::optional<std::string> getString(const std::string& key) const override {
    for (const auto& p : msg_.strs)
      if (p.name == key) return p.value;
    return std::nullopt;
  }

 private:
  dynamic_reconfigure::Config msg_;
};

template <class Config>
class LiveParameters {
 public:
  /// Applies a complete set of settings; throws (ParameterError naming the parameter) to refuse them.
  using Apply = std::function<void(const ParameterSource&)>;

  /// Starts the server on `pnh` and applies the load-time values through `apply` at once.
  LiveParameters(const ros::NodeHandle& pnh, StageDiagnostics& diagnostics, Apply apply)
      : pnh_(pnh), diagnostics_(diagnostics), apply_(std::move(apply)) {
    // The server clamps load-time values to the cfg's ranges (and writes them back) before the first
    // callback: keep what the parameter server said, so an out-of-range value is refused, not clamped.
    Config raw = Config::__getDefault__();
    raw.__fromServer__(pnh_);
    raw.__toMessage__(at_load_);
    server_ = std::make_unique<dynamic_reconfigure::Server<Config>>(mutex_, pnh_);
    server_->setCallback([this](Config& config, uint32_t) { onChange(config); });
  }

  /// Before the server starts: writes `value` to ~name when the parameter server has no ~name.
  template <class T>
  static void seed(const ros::NodeHandle& pnh, const std::string& name, const T& value) {
    if (!pnh.hasParam(name)) pnh.setParam(name, value);
  }

  bool applied() const { return applied_; }

 private:
  void onChange(Config& config) {
    dynamic_reconfigure::Config msg;
    config.__toMessage__(msg);
    const ConfigParameterSource live(msg);
    const RosParameterSource stored(pnh_);
    try {
      if (!applied_ && !checked_load_) {
        checked_load_ = true;
        refuseClamped(msg);
      }
      apply_(LayeredParameterSource(live, stored));
      last_ = config;
      applied_ = true;
      diagnostics_.clearConfigError();
    } catch (const std::exception& e) {
      if (applied_) {
        ROS_ERROR_STREAM(pnh_.getNamespace() << ": refused new parameters (" << e.what() << "); kept the old ones");
        config = last_;  // the server stores and republishes what the callback leaves here
      } else {
        ROS_ERROR_STREAM(pnh_.getNamespace() << ": bad parameter (" << e.what() << "); not running until it is fixed");
        diagnostics_.setConfigError(e.what());
      }
    }
  }

  /// Throws ParameterError naming the first load-time value the server changed to fit the cfg's range.
  void refuseClamped(const dynamic_reconfigure::Config& clamped) const {
    auto check = [](const auto& raw, const auto& now) {
      for (const auto& r : raw)
        for (const auto& n : now)
          if (r.name == n.name && r.value != n.value)
            throw ParameterError(r.name + "=" + std::to_string(r.value) + " is outside the range of its cfg");
    };
    check(at_load_.doubles, clamped.doubles);
    check(at_load_.ints, clamped.ints);
  }

  ros::NodeHandle pnh_;
  StageDiagnostics& diagnostics_;
  Apply apply_;
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<Config>> server_;
  Config last_;
  dynamic_reconfigure::Config at_load_;
  bool applied_ = false, checked_load_ = false;
};

}  // namespace depth_polygon_nav

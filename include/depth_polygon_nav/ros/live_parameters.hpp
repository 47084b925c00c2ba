// Live parameters through dynamic_reconfigure, with one policy for every nodelet:
//  - the stage reads its settings only through `XParams::from(ParameterSource)` + `validate()`; the source a
//    change is applied with is the new dynamic_reconfigure values layered over the private parameters, so
//    the same code reads load-time and live values;
//  - a change that fails (ParameterError, or any exception of `apply`) is refused: the server keeps and
//    republishes the old values, and the error is logged naming the parameter;
//  - at load, a failure is a parameter error on /diagnostics (the stage does not run) until a good value
//    comes in through dynamic_reconfigure; so is a load-time value outside the cfg's range, which the
//    server would otherwise clamp silently.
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
    load_error_ = outOfRange(pnh_);  // before the server writes its clamped values back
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
  /// The first load-time value the server would clamp to the cfg's range, as an error naming it; "" if none.
  static std::string outOfRange(const ros::NodeHandle& pnh) {
    Config raw = Config::__getDefault__();
    raw.__fromServer__(pnh);
    Config clamped = raw;
    clamped.__clamp__();
    dynamic_reconfigure::Config given, kept;
    raw.__toMessage__(given);
    clamped.__toMessage__(kept);
    auto first = [](const auto& a, const auto& b) -> std::string {
      for (size_t i = 0; i < a.size() && i < b.size(); ++i)
        if (a[i].value != b[i].value)
          return a[i].name + " = " + std::to_string(a[i].value) + " is outside its range (the nearest allowed is " +
                 std::to_string(b[i].value) + ")";
      return "";
    };
    const std::string d = first(given.doubles, kept.doubles);
    return d.empty() ? first(given.ints, kept.ints) : d;
  }

  void onChange(Config& config) {
    if (!load_error_.empty()) {  // the first call, with a clamped load-time value: refuse it
      ROS_ERROR_STREAM(pnh_.getNamespace() << ": bad parameter (" << load_error_ << "); not running until it is fixed");
      diagnostics_.setConfigError(load_error_);
      load_error_.clear();
      return;
    }
    dynamic_reconfigure::Config msg;
    config.__toMessage__(msg);
    const ConfigParameterSource live(msg);
    const RosParameterSource stored(pnh_);
    try {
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

  ros::NodeHandle pnh_;
  StageDiagnostics& diagnostics_;
  Apply apply_;
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<Config>> server_;
  Config last_;
  bool applied_ = false;
  std::string load_error_;
};

}  // namespace depth_polygon_nav

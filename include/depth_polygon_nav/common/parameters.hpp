// Where strategies and stages read their settings from, without knowing whether it is the ROS parameter
// server (ros/ros_parameter_source.hpp) or command-line options (MapParameterSource below).
#pragma once

#include <map>
#include <optional>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

/// Read-only key/value settings. Keys are relative names ("eps", "min_points").
class ParameterSource {
 public:
  virtual ~ParameterSource() = default;
  virtual std::optional<double> getDouble(const std::string& key) const = 0;
  virtual std::optional<int> getInt(const std::string& key) const = 0;
  virtual std::optional<bool> getBool(const std::string& key) const = 0;
  virtual std::optional<std::string> getString(const std::string& key) const = 0;

  double get(const std::string& key, double fallback) const { return getDouble(key).value_or(fallback); }
  int get(const std::string& key, int fallback) const { return getInt(key).value_or(fallback); }
  bool get(const std::string& key, bool fallback) const { return getBool(key).value_or(fallback); }
  std::string get(const std::string& key, const std::string& fallback) const {
    return getString(key).value_or(fallback);
  }
  std::string get(const std::string& key, const char* fallback) const { return get(key, std::string(fallback)); }
};

/// Settings held as strings (command-line options, tests). Values are parsed on access; a value that does
/// not parse as the requested type raises ParameterError naming the key.
class MapParameterSource : public ParameterSource {
 public:
  MapParameterSource() = default;
  explicit MapParameterSource(std::map<std::string, std::string> values) : values_(std::move(values)) {}

  void set(const std::string& key, const std::string& value) { values_[key] = value; }
  bool has(const std::string& key) const { return values_.count(key) > 0; }

  std::optional<double> getDouble(const std::string& key) const override;
  std::optional<int> getInt(const std::string& key) const override;
  std::optional<bool> getBool(const std::string& key) const override;
  std::optional<std::string> getString(const std::string& key) const override;

 private:
  std::map<std::string, std::string> values_;
};

/// Two sources as one: a key `first` has wins, the others come from `second` (live values over the
/// parameter server, command-line options over a file). Both must outlive this object.
class LayeredParameterSource : public ParameterSource {
 public:
  LayeredParameterSource(const ParameterSource& first, const ParameterSource& second)
      : first_(first), second_(second) {}
  std::optional<double> getDouble(const std::string& key) const override {
    auto v = first_.getDouble(key);
    return v ? v : second_.getDouble(key);
  }
  std::optional<int> getInt(const std::string& key) const override {
    auto v = first_.getInt(key);
    return v ? v : second_.getInt(key);
  }
  std::optional<bool> getBool(const std::string& key) const override {
    auto v = first_.getBool(key);
    return v ? v : second_.getBool(key);
  }
  std::optional<std::string> getString(const std::string& key) const override {
    auto v = first_.getString(key);
    return v ? v : second_.getString(key);
  }

 private:
  const ParameterSource& first_;
  const ParameterSource& second_;
};

/// Empty settings: every strategy falls back to its defaults.
class NoParameters : public ParameterSource {
 public:
  std::optional<double> getDouble(const std::string&) const override { return std::nullopt; }
  std::optional<int> getInt(const std::string&) const override { return std::nullopt; }
  std::optional<bool> getBool(const std::string&) const override { return std::nullopt; }
  std::optional<std::string> getString(const std::string&) const override { return std::nullopt; }
};

}  // namespace depth_polygon_nav

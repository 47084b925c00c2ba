// Where strategies and stages read their settings from, without knowing whether it is the ROS parameter
// server (ros/ros_parameter_source.hpp) or command-line options (MapParameterSource below).
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>

namespace depth_polygon_nav {

/// Thrown when a parameter value is malformed or out of range; the message names the parameter.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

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

/// Empty settings: every strategy falls back to its defaults.
class NoParameters : public ParameterSource {
 public:
  std::optional<double> getDouble(const std::string&) const override { return std::nullopt; }
  std::optional<int> getInt(const std::string&) const override { return std::nullopt; }
  std::optional<bool> getBool(const std::string&) const override { return std::nullopt; }
  std::optional<std::string> getString(const std::string&) const override { return std::nullopt; }
};

}  // namespace depth_polygon_nav

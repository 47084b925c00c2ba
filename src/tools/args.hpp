// Minimal option parser for dpn: "--key value" pairs and "--flag" switches. Errors are UsageError with a
// message that names the option, which dpn prints as its one line before exiting non-zero.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav::tools {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  /// Parses argv after the subcommand name. `flags` are options that take no value.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& flags = {});

  bool has(const std::string& key) const { return values_.count(key) > 0; }
  bool help() const { return has("help"); }
  std::string str(const std::string& key) const;  ///< required
  std::string str(const std::string& key, const std::string& fallback) const;
  double num(const std::string& key) const;  ///< required
  double num(const std::string& key, double fallback) const;
  int integer(const std::string& key, int fallback) const;
  /// A comma-separated list of numbers ("-3.5,2"); `count` > 0 demands exactly that many.
  std::vector<double> list(const std::string& key, size_t count = 0) const;
  /// Fails on any option not in `known` (catches typos such as --eps-).
  void allowOnly(const std::set<std::string>& known) const;
  /// All options as strings, for strategies that read their own settings.
  MapParameterSource asParameters() const { return MapParameterSource(values_); }

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace depth_polygon_nav::tools

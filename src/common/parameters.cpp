#include "depth_polygon_nav/common/parameters.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace depth_polygon_nav {

namespace {
[[noreturn]] void badValue(const std::string& key, const std::string& value, const char* type) {
  throw ParameterError("parameter '" + key + "': '" + value + "' is not " + type);
}
}  // namespace

std::optional<double> MapParameterSource::getDouble(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  const char* s = it->second.c_str();
  char* end = nullptr;
  double v = std::strtod(s, &end);
  if (end == s || *end != '\0') badValue(key, it->second, "a number");
  return v;
}

std::optional<int> MapParameterSource::getInt(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  const char* s = it->second.c_str();
  char* end = nullptr;
  long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0') badValue(key, it->second, "an integer");
  return static_cast<int>(v);
}

std::optional<bool> MapParameterSource::getBool(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  std::string v = it->second;
  std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
  if (v == "true" || v == "1" || v == "yes" || v.empty()) return true;
  if (v == "false" || v == "0" || v == "no") return false;
  badValue(key, it->second, "a boolean");
}

std::optional<std::string> MapParameterSource::getString(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

}  // namespace depth_polygon_nav

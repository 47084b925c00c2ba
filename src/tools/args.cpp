#include "args.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace depth_polygon_nav::tools {

namespace {
double parseNumber(const std::string& key, const std::string& text) {
  const char* s = text.c_str();
  char* end = nullptr;
  double v = std::strtod(s, &end);
  if (text.empty() || end == s || *end != '\0' || !std::isfinite(v))
    throw UsageError("--" + key + ": '" + text + "' is not a finite number");
  return v;
}
}  // namespace

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& flags) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "-h" || a == "--help") {
      values_["help"] = "";
      continue;
    }
    if (a.size() < 3 || a.compare(0, 2, "--") != 0) throw UsageError("unexpected argument '" + a + "'");
    std::string key = a.substr(2);
    std::string value;
    auto eq = key.find('=');
    if (eq != std::string::npos) {
      value = key.substr(eq + 1);
      key = key.substr(0, eq);
    } else if (flags.count(key)) {
      value = "true";
    } else {
      // Values may start with '-' (negative coordinates such as "--start -3.5,2").
      if (i + 1 >= argv.size()) throw UsageError("--" + key + " needs a value");
      value = argv[++i];
    }
    values_[key] = value;
  }
}

std::string Args::str(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw UsageError("--" + key + " is required");
  return it->second;
}

std::string Args::str(const std::string& key, const std::string& fallback) const {
  auto it = values_.find(key);
  return it == values_.end() ? fallback : it->second;
}

double Args::num(const std::string& key) const { return parseNumber(key, str(key)); }

double Args::num(const std::string& key, double fallback) const {
  return has(key) ? parseNumber(key, str(key)) : fallback;
}

int Args::integer(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  double v = parseNumber(key, str(key));
  if (v != std::floor(v)) throw UsageError("--" + key + ": '" + str(key) + "' is not an integer");
  return static_cast<int>(v);
}

std::vector<double> Args::list(const std::string& key, size_t count) const {
  std::string text = str(key);
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(parseNumber(key, item));
  if (count > 0 && out.size() != count)
    throw UsageError("--" + key + ": expected " + std::to_string(count) + " comma-separated numbers, got '" + text +
                     "'");
  return out;
}

void Args::allowOnly(const std::set<std::string>& known) const {
  for (const auto& [k, v] : values_)
    if (k != "help" && !known.count(k)) throw UsageError("unknown option --" + k);
}

}  // namespace depth_polygon_nav::tools

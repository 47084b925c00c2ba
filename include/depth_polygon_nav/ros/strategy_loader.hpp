// Builds strategies by their pluginlib name ("depth_polygon_nav/DbscanClustering"). The dpn tool and the nodelets
// both go through this, so what the tool measures is what the robot runs. The loader must outlive every
// strategy it created (pluginlib unloads the library with it), so keep it as a member next to them.
#pragma once

#include <memory>
#include <pluginlib/class_loader.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

/// Thrown when no plugin of that name is declared or it fails to load; the message lists the known names.
class StrategyLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class Base>
class StrategyLoader {
 public:
  /// base_class is the fully qualified C++ name, e.g. "depth_polygon_nav::ClusteringStrategy".
  explicit StrategyLoader(const std::string& base_class) : loader_("depth_polygon_nav", base_class) {}

  /// A short name without a package ("DBSCAN") means one of ours ("depth_polygon_nav/DbscanClustering").
  static std::string fullName(const std::string& type) {
    return type.find('/') == std::string::npos ? "depth_polygon_nav/" + type : type;
  }

  /// Creates and initializes the strategy; instance_name is its name and parameter namespace.
  /// `type` may be the full plugin name or a short one (see fullName()).
  std::shared_ptr<Base> create(const std::string& short_or_full_type, const std::string& instance_name,
                               const ParameterSource& params) {
    const std::string type = fullName(short_or_full_type);
    if (!loader_.isClassAvailable(type)) {
      std::string known;
      for (const auto& n : loader_.getDeclaredClasses()) known += (known.empty() ? "" : ", ") + n;
      throw StrategyLoadError("unknown strategy '" + type + "' (known: " + known + ")");
    }
    boost::shared_ptr<Base> made;
    try {
      made = loader_.createInstance(type);
    } catch (const pluginlib::PluginlibException& e) {
      throw StrategyLoadError("cannot load strategy '" + type + "': " + e.what());
    }
    made->initialize(instance_name, params);
    // Hand out a std::shared_ptr that keeps the boost one (and so pluginlib's bookkeeping) alive.
    return std::shared_ptr<Base>(made.get(), [made](Base*) mutable { made.reset(); });
  }

  std::vector<std::string> declared() { return loader_.getDeclaredClasses(); }

 private:
  pluginlib::ClassLoader<Base> loader_;
};

}  // namespace depth_polygon_nav

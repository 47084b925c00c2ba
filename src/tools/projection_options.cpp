#include "projection_options.hpp"

namespace depth_polygon_nav::tools {

const std::set<std::string>& projectionOptions() {
  static const std::set<std::string> names{"h-min", "h-max", "min-range", "max-range"};
  return names;
}

DepthProjectionParams projectionParams(const Args& args) {
  DepthProjectionParams params;
  params.h_min = args.num("h-min", params.h_min);
  params.h_max = args.num("h-max", params.h_max);
  params.min_range = args.num("min-range", params.min_range);
  params.max_range = args.num("max-range", params.max_range);
  try {
    params.validate();
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
  return params;
}

}  // namespace depth_polygon_nav::tools

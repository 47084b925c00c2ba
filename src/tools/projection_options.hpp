// The depth front end's options shared by `dpn project` and `dpn project-bag`:
// --h-min, --h-max, --min-range, --max-range.
#pragma once

#include <set>
#include <string>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "args.hpp"

namespace depth_polygon_nav::tools {

const std::set<std::string>& projectionOptions();
/// The defaults overridden by the options given; throws UsageError for an inconsistent set.
DepthProjectionParams projectionParams(const Args& args);

}  // namespace depth_polygon_nav::tools

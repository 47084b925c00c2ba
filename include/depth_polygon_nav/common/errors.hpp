// The two errors every stage throws. Both derive from std::invalid_argument, so a caller that only needs
// "this was refused" catches that; the message always says what is wrong and, for parameters, which one.
#pragma once

#include <stdexcept>

namespace depth_polygon_nav {

/// Input data a stage refuses: inconsistent sizes, non-finite values, unknown encodings, too many points.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A setting that is malformed or out of range; the message names the parameter.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace depth_polygon_nav

#include "depth_polygon_nav/grid/occupancy_grid.hpp"

#include <cmath>
#include <string>

#include "depth_polygon_nav/perception/camera_model.hpp"

namespace depth_polygon_nav {

double logOdds(double p) { return std::log(p / (1.0 - p)); }

void LogOddsParams::validate() const {
  const std::pair<const char*, double> all[] = {{"p_hit", p_hit}, {"p_miss", p_miss},         {"p_min", p_min},
                                                {"p_max", p_max}, {"p_occupied", p_occupied}, {"p_free", p_free}};
  for (const auto& [name, p] : all)
    if (!(p > 0.0 && p < 1.0)) throw InputError(std::string(name) + " = " + std::to_string(p) + " is not in (0, 1)");
  // Each relation of p_min < p_miss < 0.5 < p_hit < p_max, p_min <= p_free <= p_occupied <= p_max, named
  // after the value it is checked on.
  auto require = [](bool ok, const char* name, double p, const std::string& rule) {
    if (!ok) throw InputError(std::string(name) + " = " + std::to_string(p) + " must be " + rule);
  };
  require(p_miss < 0.5, "p_miss", p_miss, "below 0.5");
  require(p_hit > 0.5, "p_hit", p_hit, "above 0.5");
  require(p_min < p_miss, "p_min", p_min, "below p_miss (" + std::to_string(p_miss) + ")");
  require(p_max > p_hit, "p_max", p_max, "above p_hit (" + std::to_string(p_hit) + ")");
  require(p_free >= p_min, "p_free", p_free, "at least p_min (" + std::to_string(p_min) + ")");
  require(p_free <= p_occupied, "p_free", p_free, "at most p_occupied (" + std::to_string(p_occupied) + ")");
  require(p_occupied <= p_max, "p_occupied", p_occupied, "at most p_max (" + std::to_string(p_max) + ")");
}

OccupancyGrid2D::OccupancyGrid2D(const GridWindow& window, const LogOddsParams& params)
    : params_(params), cells_(window, 0.0f) {
  params_.validate();
  if (!(window.resolution > 0.0) || !std::isfinite(window.resolution) || window.width <= 0 || window.height <= 0)
    throw InputError("grid window needs a positive resolution and size");
  hit_ = static_cast<float>(logOdds(params_.p_hit));
  miss_ = static_cast<float>(logOdds(params_.p_miss));
  min_ = static_cast<float>(logOdds(params_.p_min));
  max_ = static_cast<float>(logOdds(params_.p_max));
  occupied_ = static_cast<float>(logOdds(params_.p_occupied));
  free_ = static_cast<float>(logOdds(params_.p_free));
}

void OccupancyGrid2D::states(std::vector<int8_t>& out) const {
  const std::vector<float>& v = cells_.data();
  out.resize(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = stateOf(v[i]);
}

}  // namespace depth_polygon_nav

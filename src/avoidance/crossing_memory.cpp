#include "depth_polygon_nav/avoidance/crossing_memory.hpp"

#include <cmath>
#include <string>

#include "depth_polygon_nav/avoidance/point_thinning.hpp"  // cellKey
#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

void CrossingMemoryParams::validate() const {
  auto refuse = [](const char* name, const char* rule, double value) {
    throw ParameterError(std::string("crossing memory: ") + name + " must be " + rule + ", got " +
                         std::to_string(value));
  };
  if (!(cell > 0.0) || !std::isfinite(cell)) refuse("crossing_cell", "> 0 m", cell);
  if (!(memory >= 0.0) || !std::isfinite(memory)) refuse("crossing_memory", ">= 0 s", memory);
  if (!(along_path_cosine >= 0.0 && along_path_cosine <= 1.0))
    refuse("crossing_along_path_cosine", "in [0, 1]", along_path_cosine);
}

CrossingMemoryParams CrossingMemoryParams::from(const ParameterSource& source) {
  CrossingMemoryParams p;
  p.cell = source.get("crossing_cell", p.cell);
  p.memory = source.get("crossing_memory", p.memory);
  p.along_path_cosine = source.get("crossing_along_path_cosine", p.along_path_cosine);
  p.validate();
  return p;
}

CrossingMemory::CrossingMemory(const CrossingMemoryParams& params) : params_(params) { params_.validate(); }

void CrossingMemory::setParams(const CrossingMemoryParams& params) {
  params.validate();
  const bool regrid = params.cell != params_.cell;
  params_ = params;
  if (!regrid) return;
  const auto old = std::move(cells_);
  cells_.clear();
  for (const auto& kept : old) {
    const auto cell = cellKey(kept.second.point, 1.0 / params_.cell);
    if (!cell) continue;
    const auto known = cells_.find(*cell);
    if (known == cells_.end())
      keep(*cell, kept.second);
    else if (known->second.time < kept.second.time)
      known->second = kept.second;
  }
  points_.clear();
  for (const auto& kept : cells_) points_.push_back(kept.second.point);
}

void CrossingMemory::clear() {
  cells_.clear();
  points_.clear();
}

bool CrossingMemory::crosses(const MovingPoint& m, const Point2& path_direction) const {
  const double along = path_direction.norm();
  if (!(along > 0.0)) return false;
  return std::abs(m.velocity.dot(path_direction)) <= params_.along_path_cosine * m.velocity.norm() * along;
}

void CrossingMemory::keep(uint64_t cell, const Place& place) {
  const auto known = cells_.find(cell);
  if (known != cells_.end())
    known->second = place;  // refreshed also when the memory is full
  else if (cells_.size() < kMaxCells)
    cells_.emplace(cell, place);
}

void CrossingMemory::update(const MovingPoints& moving, const Point2& path_direction, double now) {
  for (const MovingPoint& m : moving) {
    if (!crosses(m, path_direction)) continue;
    const auto cell = cellKey(m.position, 1.0 / params_.cell);
    if (cell) keep(*cell, Place{m.position, now});
  }
  points_.clear();
  for (auto it = cells_.begin(); it != cells_.end();) {
    if (now - it->second.time > params_.memory || now < it->second.time) {
      it = cells_.erase(it);
    } else {
      points_.push_back(it->second.point);
      ++it;
    }
  }
}

}  // namespace depth_polygon_nav

#include "depth_polygon_nav/grid/grid_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "depth_polygon_nav/grid/grid_ray_cast.hpp"

namespace depth_polygon_nav {

namespace {
const GridFusionParams& validated(const GridFusionParams& p) {
  p.validate();
  return p;
}
}  // namespace

GridFusion::GridFusion(const GridFusionParams& params)
    : params_(validated(params)),
      kinect_(params.window(), params.kinect),
      laser_(params.window(), params.laser),
      fused_(params.window().size(), kCellUnknown),
      fused_window_(params.window()),
      marked_(params.window().size(), 0) {}

void GridFusion::centreOn(const Point2& p) {
  const Cell origin = window().originCentredOn(p);
  kinect_.moveTo(origin);
  laser_.moveTo(origin);
  placed_ = true;
}

void GridFusion::follow(const Point2& sensor) {
  if (!isFinite(sensor)) return;
  if (!placed_ || (sensor - window().centrePoint()).cwiseAbs().maxCoeff() > params_.recentre_distance) centreOn(sensor);
}

KinectUpdateCounts GridFusion::addKinect(const Points2& points, const ViewFootprint& footprint) {
  KinectUpdateCounts counts;
  if (!footprint.empty()) follow(footprint.apex);
  const GridWindow& w = window();
  hits_.clear();
  for (const Point2& p : points) {
    if (!isFinite(p)) continue;
    ++counts.points;
    const Cell c = w.cellOf(p);
    if (!w.contains(c)) {
      ++counts.outside;
      continue;
    }
    uint8_t& m = marked_[w.index(c)];
    if (!m) {
      m = 1;
      hits_.push_back(c);
    }
  }
  // What the frame saw without a point in it is free: visit the footprint's bounding box.
  if (!footprint.empty()) {
    Point2 lo = footprint.apex, hi = footprint.apex;
    double gap = 0.0, reach = 0.0;
    for (size_t i = 1; i < footprint.bearings.size(); ++i)
      gap = std::max(gap, footprint.bearings[i] - footprint.bearings[i - 1]);
    for (const Point2& p : footprint.outline()) {
      if (!isFinite(p)) continue;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      reach = std::max(reach, (p - footprint.apex).norm());
    }
    // Between two sampled bearings the boundary is an arc, which bulges out of the outline's chord.
    const double bulge = reach * (1.0 - std::cos(0.5 * gap)) + w.resolution;
    Cell c0 = w.cellOf(lo - Point2(bulge, bulge)), c1 = w.cellOf(hi + Point2(bulge, bulge));
    c0 = c0.cwiseMax(Cell(0, 0));
    c1 = c1.cwiseMin(Cell(w.width - 1, w.height - 1));
    for (int y = c0.y(); y <= c1.y(); ++y)
      for (int x = c0.x(); x <= c1.x(); ++x) {
        const Cell c(x, y);
        if (marked_[w.index(c)] || !footprint.contains(w.cellCentre(c))) continue;
        kinect_.miss(c);
        ++counts.cleared_cells;
      }
  }
  for (const Cell& c : hits_) {
    kinect_.hit(c);
    marked_[w.index(c)] = 0;
  }
  counts.occupied_cells = hits_.size();
  return counts;
}

LaserUpdateCounts GridFusion::addScan(const PlanarScan& scan, const ScanPose& laser) {
  scan.validate();
  LaserUpdateCounts counts;
  counts.beams = scan.ranges.size();
  if (!isFinite(laser.origin) || !std::isfinite(laser.yaw)) {
    counts.skipped = counts.beams;
    return counts;
  }
  follow(laser.origin);
  const GridWindow& w = window();
  const Cell from = w.cellOf(laser.origin);
  const double clear_range =
      params_.laser_max_range > 0.0 ? std::min(params_.laser_max_range, scan.range_max) : scan.range_max;

  // The end cell of every beam first, so that no beam clears a cell another beam of this scan hit
  // (neighbouring beams graze a wall's cells at shallow angles).
  struct Beam {
    Cell end;
    bool hit;
  };
  std::vector<Beam> beams;
  beams.reserve(scan.ranges.size());
  hits_.clear();
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (std::isnan(r) || r < scan.range_min) {
      ++counts.skipped;
      continue;
    }
    const bool hit = r < scan.range_max && r <= clear_range;
    if (hit)
      ++counts.hits;
    else
      ++counts.clear_only;
    const double a = laser.bearing(scan.angle(i));
    const double t = hit ? r : clear_range;
    const Cell end = w.cellOf(laser.origin + t * Point2(std::cos(a), std::sin(a)));
    beams.push_back({end, hit});
    if (hit && w.contains(end)) {
      uint8_t& m = marked_[w.index(end)];
      if (!m) {
        m = 1;
        hits_.push_back(end);
      }
    }
  }
  const bool inside = w.contains(from);
  for (const Beam& b : beams) {
    bresenham(from, b.end, [&](const Cell& c) {
      if (c == b.end && b.hit) return false;
      if (!w.contains(c)) return !inside;  // a ray from inside never comes back once it left
      if (!marked_[w.index(c)]) laser_.miss(c);
      return true;
    });
  }
  for (const Cell& c : hits_) {
    laser_.hit(c);
    marked_[w.index(c)] = 0;
  }
  return counts;
}

const std::vector<int8_t>& GridFusion::fuse() {
  const GridWindow& w = window();
  fused_window_ = w;
  fused_.resize(w.size());
  for (int y = 0; y < w.height; ++y)
    for (int x = 0; x < w.width; ++x) {
      const Cell c(x, y);
      fused_[w.index(c)] = kinect_.occupied(c) ? kCellOccupied : laser_.state(c);
    }
  return fused_;
}

void GridFusion::virtualScan(const ScanPose& sensor, PlanarScan& scan) const {
  scan.validate();
  const GridWindow& w = fused_window_;
  const bool unknown_blocks = params_.unknown_is_obstacle;
  auto blocked = [&](const Cell& c) {
    const int8_t s = fused_[w.index(c)];
    return s == kCellOccupied || (unknown_blocks && s == kCellUnknown);
  };
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = castRay(w, sensor.origin, sensor.bearing(scan.angle(i)), scan.range_min, scan.range_max, blocked);
    scan.ranges[i] = static_cast<float>(r);
  }
}

}  // namespace depth_polygon_nav

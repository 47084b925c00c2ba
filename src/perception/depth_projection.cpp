#include "depth_polygon_nav/perception/depth_projection.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace depth_polygon_nav {

namespace {
constexpr double kPi = 3.14159265358979323846;

double wrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}
}  // namespace

void DepthProjectionParams::validate() const {
  if (!(std::isfinite(min_range) && std::isfinite(max_range) && min_range >= 0 && max_range > min_range))
    throw ParameterError("need 0 <= min_range < max_range, got min_range=" + std::to_string(min_range) +
                         " max_range=" + std::to_string(max_range));
  if (!(std::isfinite(h_min) && std::isfinite(h_max) && h_max > h_min))
    throw ParameterError("need h_min < h_max, got h_min=" + std::to_string(h_min) + " h_max=" + std::to_string(h_max));
  if (footprint_columns < 2) throw ParameterError("footprint_columns must be at least 2");
  if (!(std::isfinite(footprint_margin) && footprint_margin >= 0))
    throw ParameterError("footprint_margin must be >= 0");
  if (max_image_pixels < 1) throw ParameterError("max_image_pixels must be >= 1");
}

DepthProjectionParams DepthProjectionParams::from(const ParameterSource& source) {
  DepthProjectionParams p;
  p.min_range = source.get("min_range", p.min_range);
  p.max_range = source.get("max_range", p.max_range);
  p.h_min = source.get("h_min", p.h_min);
  p.h_max = source.get("h_max", p.h_max);
  p.footprint_columns = source.get("footprint_columns", p.footprint_columns);
  p.footprint_margin = source.get("footprint_margin", p.footprint_margin);
  p.max_image_pixels = source.get("max_image_pixels", p.max_image_pixels);
  p.validate();
  return p;
}

bool ViewFootprint::contains(const Point2& p) const {
  if (empty()) return false;
  const Point2 d = p - apex;
  const double phi = wrapAngle(std::atan2(d.y(), d.x()) - centre_bearing);
  if (phi < bearings.front() || phi > bearings.back()) return false;
  size_t i = std::upper_bound(bearings.begin(), bearings.end(), phi) - bearings.begin();
  i = std::min(std::max<size_t>(i, 1), bearings.size() - 1);
  // Between two sampled bearings only what both saw counts as seen: keeps points in doubt.
  const double lo = std::max(near[i - 1], near[i]);
  const double hi = std::min(far[i - 1], far[i]);
  if (hi <= lo) return false;
  const double r = d.norm();
  return r >= lo && r <= hi;
}

Points2 ViewFootprint::outline() const {
  Points2 out;
  if (empty()) return out;
  auto at = [&](size_t i, double r) {
    const double a = centre_bearing + bearings[i];
    return Point2(apex.x() + r * std::cos(a), apex.y() + r * std::sin(a));
  };
  for (size_t i = 0; i < bearings.size(); ++i) out.push_back(at(i, std::min(near[i], far[i])));
  for (size_t i = bearings.size(); i-- > 0;) out.push_back(at(i, far[i]));
  return out;
}

namespace {
/// Newton steps on the distortion model from `ray` until it reprojects onto `target` (px); true when within
/// DepthProjector::kMaxUndistortionError. OpenCV's fixed-point iteration stalls under strong
/// rational_polynomial distortion (pixels off at the corners), so its answer is only the start.
bool refineRay(const CameraModel& camera, const Eigen::Vector2d& target, Eigen::Vector2d& ray) {
  constexpr double kStep = 1e-7;
  Eigen::Vector2d error = camera.pixel(ray) - target;
  for (int it = 0; it < 20 && error.norm() > 1e-4; ++it) {
    Eigen::Matrix2d J;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d h = Eigen::Vector2d::Zero();
      h[k] = kStep;
      J.col(k) = (camera.pixel(ray + h) - camera.pixel(ray - h)) / (2 * kStep);
    }
    if (!(std::abs(J.determinant()) > 1e-12)) break;  // folded-over model: no local inverse
    const Eigen::Vector2d step = J.inverse() * error;
    if (!step.allFinite()) break;
    ray -= step;
    error = camera.pixel(ray) - target;
  }
  return ray.allFinite() && error.norm() <= DepthProjector::kMaxUndistortionError;
}
}  // namespace

DepthProjector::DepthProjector(const CameraModel& camera, const DepthProjectionParams& params)
    : camera_(camera), params_(params) {
  camera_.validate();
  params_.validate();
  const size_t n = static_cast<size_t>(camera_.width) * camera_.height;
  if (n > static_cast<size_t>(params_.max_image_pixels))
    throw InputError("camera of " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height) +
                     " pixels is beyond max_image_pixels " + std::to_string(params_.max_image_pixels));
  ray_x_.resize(n);
  ray_y_.resize(n);
  if (!camera_.distorted()) {
    for (int v = 0; v < camera_.height; ++v)
      for (int u = 0; u < camera_.width; ++u) {
        const size_t i = static_cast<size_t>(v) * camera_.width + u;
        ray_x_[i] = static_cast<float>((u - camera_.cx) / camera_.fx);  // eq. 3.9 divided by Z
        ray_y_[i] = static_cast<float>((v - camera_.cy) / camera_.fy);  // eq. 3.10 divided by Z
      }
    requireFiniteRays();
    return;
  }
  // Distorted lens: undo the distortion once per pixel, so each frame only scales the rays by depth.
  std::vector<cv::Point2f> pixels(n), rays;
  for (int v = 0; v < camera_.height; ++v)
    for (int u = 0; u < camera_.width; ++u) pixels[static_cast<size_t>(v) * camera_.width + u] = cv::Point2f(u, v);
  cv::Matx33d K(camera_.fx, 0, camera_.cx, 0, camera_.fy, camera_.cy, 0, 0, 1);
  cv::undistortPoints(pixels, rays, K, camera_.D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-9));
  ray_ok_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector2d ray(rays[i].x, rays[i].y);
    ray_ok_[i] = refineRay(camera_, Eigen::Vector2d(pixels[i].x, pixels[i].y), ray) ? 1 : 0;
    if (!ray_ok_[i]) ray = Eigen::Vector2d(rays[i].x, rays[i].y);  // finite for the footprint; never a point
    ray_x_[i] = static_cast<float>(ray.x());
    ray_y_[i] = static_cast<float>(ray.y());
  }
  requireFiniteRays();
}

void DepthProjector::requireFiniteRays() const {
  // A valid but extreme K (a focal length of 1e-320 px) or distortion can give rays beyond float's range.
  for (size_t i = 0; i < ray_x_.size(); ++i)
    if (!std::isfinite(ray_x_[i]) || !std::isfinite(ray_y_[i]))
      throw InputError("camera intrinsics give a non-finite ray at pixel " + std::to_string(i % camera_.width) + "," +
                       std::to_string(i / camera_.width));
}

bool DepthProjector::ray(int u, int v, Eigen::Vector2d& out) const {
  if (u < 0 || v < 0 || u >= camera_.width || v >= camera_.height) return false;
  const size_t i = static_cast<size_t>(v) * camera_.width + u;
  out = Eigen::Vector2d(ray_x_[i], ray_y_[i]);
  return ray_ok_.empty() || ray_ok_[i] != 0;
}

ProjectionResult DepthProjector::project(const DepthView& depth, const Eigen::Isometry3d& world_T_optical) const {
  ProjectionResult out;
  project(depth, world_T_optical, out);
  return out;
}

void DepthProjector::project(const DepthView& depth, const Eigen::Isometry3d& world_T_optical,
                             ProjectionResult& out) const {
  if (depth.width != camera_.width || depth.height != camera_.height)
    throw InputError("depth image is " + std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                     " but the camera info says " + std::to_string(camera_.width) + "x" +
                     std::to_string(camera_.height));
  const size_t pixel_bytes = depth.encoding == DepthView::Encoding::kMillimetres16U ? 2 : 4;
  if (depth.data == nullptr || depth.step < pixel_bytes * depth.width)
    throw InputError("depth image row step " + std::to_string(depth.step) + " is shorter than its width");
  // The loop below works in float: a pose beyond its range would turn into infinite points.
  if (!world_T_optical.matrix().allFinite() || !world_T_optical.matrix().cast<float>().allFinite())
    throw InputError("camera pose is not finite");

  out.footprint = ViewFootprint();
  out.counts = ProjectionCounts();
  out.counts.pixels = static_cast<size_t>(depth.width) * depth.height;
  // Storage a much larger earlier frame left behind is given back, so the reused buffer stays bounded.
  if (out.points.capacity() > 2 * out.counts.pixels) Points2().swap(out.points);
  // Room for every pixel, written through a pointer and cut to size at the end; Eigen's default
  // constructor does nothing, so this costs no pass over the memory, and a reused `out` allocates once.
  out.points.resize(out.counts.pixels);
  Point2* next = out.points.data();

  const Eigen::Matrix3f R = world_T_optical.linear().cast<float>();
  const Eigen::Vector3f t = world_T_optical.translation().cast<float>();
  const float min_r = static_cast<float>(params_.min_range), max_r = static_cast<float>(params_.max_range);
  const float h_min = static_cast<float>(params_.h_min), h_max = static_cast<float>(params_.h_max);
  const Point2 apex(world_T_optical.translation().x(), world_T_optical.translation().y());
  const float ax = static_cast<float>(apex.x()), ay = static_cast<float>(apex.y());

  // Footprint bins: squared horizontal ranges seen per group of columns.
  const int bins = std::min(params_.footprint_columns, depth.width);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> far_sq(bins, 0.0f), obstacle_sq(bins, kInf);
  std::vector<int> column_bin(depth.width);
  for (int u = 0; u < depth.width; ++u) column_bin[u] = static_cast<int>(static_cast<long>(u) * bins / depth.width);

  // World direction of a pixel's ray scaled to unit optical depth: P_world = d * dir + t (eq. 3.13).
  // Without distortion the ray is separable, dir = R (x_u, y_v, 1) = colTerm(u) + rowTerm(v), so a frame
  // needs one pass over the columns instead of a rotation per pixel.
  const bool separable = !camera_.distorted();
  std::vector<Eigen::Vector3f> column_term(depth.width);
  for (int u = 0; u < depth.width; ++u) column_term[u] = R.col(0) * ray_x_[u];
  const float t_x = t.x(), t_y = t.y(), t_z = t.z();
  size_t valid = 0;
  auto scan = [&](auto millimetres) {
    constexpr bool kMillimetres = decltype(millimetres)::value;
    for (int v = 0; v < depth.height; ++v) {
      const auto* row = static_cast<const uint8_t*>(depth.data) + static_cast<size_t>(v) * depth.step;
      const size_t base = static_cast<size_t>(v) * depth.width;
      const Eigen::Vector3f row_term = R.col(1) * ray_y_[base] + R.col(2);
      // The farthest return of a column changes slowly from row to row: every 4th row is enough for it.
      const bool sample_far = (v & 3) == 0 || v == depth.height - 1;
      for (int u = 0; u < depth.width; ++u) {
        float d;
        if constexpr (kMillimetres) {
          uint16_t raw;
          std::memcpy(&raw, row + 2 * u, 2);
          d = raw * 0.001f;
        } else {
          std::memcpy(&d, row + 4 * u, 4);
        }
        // 0 is no return, whatever min_range says; NaN fails every comparison, inf the upper bound.
        if (!(d > 0.0f && d >= min_r && d <= max_r)) continue;
        if (!separable && !ray_ok_[base + u]) continue;
        ++valid;
        const Eigen::Vector3f dir =
            separable ? Eigen::Vector3f(column_term[u] + row_term)
                      : Eigen::Vector3f(R * Eigen::Vector3f(ray_x_[base + u], ray_y_[base + u], 1.0f));
        const float z = d * dir.z() + t_z;
        const bool in_band = z > h_min && z < h_max;  // eq. 3.14
        if (!in_band && !sample_far) continue;
        const float x = d * dir.x() + t_x, y = d * dir.y() + t_y;
        const float dx = x - ax, dy = y - ay;
        const float r2 = dx * dx + dy * dy;
        const int b = column_bin[u];
        if (sample_far) far_sq[b] = std::max(far_sq[b], r2);
        if (in_band) {
          *next++ = Point2(x, y);
          obstacle_sq[b] = std::min(obstacle_sq[b], r2);
        }
      }
    }
  };
  if (depth.encoding == DepthView::Encoding::kMillimetres16U) {
    scan(std::true_type{});
  } else {
    scan(std::false_type{});
  }
  out.points.resize(static_cast<size_t>(next - out.points.data()));
  out.counts.valid = valid;
  out.counts.in_band = out.points.size();

  // Bearing of each bin: its centre column's optical ray (at the principal row) projected on the ground.
  ViewFootprint& fp = out.footprint;
  fp.apex = apex;
  const Eigen::Vector3d axis = world_T_optical.linear().col(2);
  if (std::hypot(axis.x(), axis.y()) < 1e-6) return;  // looking straight down: no bearing to speak of
  fp.centre_bearing = std::atan2(axis.y(), axis.x());
  struct Bin {
    double bearing, near, far;
  };
  std::vector<Bin> sampled;
  const int cy = std::clamp(static_cast<int>(std::lround(camera_.cy)), 0, depth.height - 1);
  const Eigen::Vector3d origin = world_T_optical.translation();
  for (int b = 0; b < bins; ++b) {
    const int u = std::min(depth.width - 1, static_cast<int>((b + 0.5) * depth.width / bins));
    auto worldRay = [&](int row) {
      const size_t i = static_cast<size_t>(row) * depth.width + u;
      return Eigen::Vector3d(world_T_optical.linear() * Eigen::Vector3d(ray_x_[i], ray_y_[i], 1.0));
    };
    const Eigen::Vector3d centre = worldRay(cy);
    Bin s;
    s.bearing = wrapAngle(std::atan2(centre.y(), centre.x()) - fp.centre_bearing);
    // Near end: where the column's lowest ray comes down to h_min. Nearer than that, a low obstacle
    // would pass under the view, so stored points there were not re-observed.
    const Eigen::Vector3d low = worldRay(depth.height - 1);
    double near = 0.0;
    if (origin.z() > params_.h_min) {
      near = low.z() < 0 ? (params_.h_min - origin.z()) / low.z() * std::hypot(low.x(), low.y())
                         : std::numeric_limits<double>::infinity();
    }
    near = std::max(near, params_.min_range * std::hypot(low.x(), low.y()) / low.norm());
    s.near = near;
    // The margin lets a re-observed surface replace its own earlier, slightly noisier points.
    s.far = far_sq[b] > 0.0f ? std::sqrt(far_sq[b]) + params_.footprint_margin : 0.0;
    if (obstacle_sq[b] < kInf) s.far = std::min(s.far, std::sqrt(obstacle_sq[b]) + params_.footprint_margin);
    sampled.push_back(s);
  }
  std::sort(sampled.begin(), sampled.end(), [](const Bin& a, const Bin& b) { return a.bearing < b.bearing; });
  for (const Bin& s : sampled) {
    if (!fp.bearings.empty() && s.bearing <= fp.bearings.back()) continue;  // columns folded onto one bearing
    fp.bearings.push_back(s.bearing);
    fp.near.push_back(s.near);
    fp.far.push_back(s.far);
  }
}

}  // namespace depth_polygon_nav

#include "depth_polygon_nav/sim/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

namespace depth_polygon_nav::sim {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

/// Entry distance of the ray o + t d into the axis-aligned box |x| <= h, or +inf. t is in units of d.
inline float slabEntry(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& h) {
  float t_near = 0.0f, t_far = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12f) {
      if (std::abs(o[i]) > h[i]) return kInf;
      continue;
    }
    const float inv = 1.0f / d[i];
    float t0 = (-h[i] - o[i]) * inv, t1 = (h[i] - o[i]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return kInf;
  }
  return t_near > 0.0f ? t_near : kInf;  // a camera inside a solid sees nothing of it
}

/// Entry distance into the upright cylinder x^2 + y^2 <= r^2, |z| <= hz (local frame), or +inf.
inline float cylinderEntry(const Eigen::Vector3f& o, const Eigen::Vector3f& d, float r, float hz) {
  float best = kInf;
  const float a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-12f) {
    const float b = o.x() * d.x() + o.y() * d.y();
    const float c = o.x() * o.x() + o.y() * o.y() - r * r;
    const float disc = b * b - a * c;
    if (disc >= 0.0f) {
      const float t = (-b - std::sqrt(disc)) / a;
      if (t > 0.0f && std::abs(o.z() + t * d.z()) <= hz) best = t;
    }
  }
  if (std::abs(d.z()) > 1e-12f) {
    for (float cap : {hz, -hz}) {
      const float t = (cap - o.z()) / d.z();
      if (t > 0.0f && t < best) {
        const float x = o.x() + t * d.x(), y = o.y() + t * d.y();
        if (x * x + y * y <= r * r) best = t;
      }
    }
  }
  return best;
}

Eigen::Isometry3d shapeInWorld(const Shape& s) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(s.center.x(), s.center.y(), (s.z_min + s.z_max) / 2);
  t.linear() =
      Eigen::AngleAxisd(s.kind == Shape::Kind::kBox ? s.yaw : 0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}
}  // namespace

DepthRenderer::DepthRenderer(const CameraModel& camera, double max_depth)
    : camera_(camera), max_depth_(max_depth), distorted_(camera.distorted()) {
  camera_.validate();
  if (!(max_depth > 0)) throw InputError("renderer max_depth must be positive");
  const size_t n = static_cast<size_t>(camera_.width) * camera_.height;
  ray_x_.resize(n);
  ray_y_.resize(n);
  std::vector<cv::Point2f> pix;
  pix.reserve(n);
  for (int v = 0; v < camera_.height; ++v)
    for (int u = 0; u < camera_.width; ++u) pix.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> rays = pix;
  if (distorted_) {
    cv::Matx33d k(camera_.fx, 0, camera_.cx, 0, camera_.fy, camera_.cy, 0, 0, 1);
    cv::undistortPoints(pix, rays, k, camera_.D);
  } else {
    for (auto& p : rays)
      p = cv::Point2f(static_cast<float>((p.x - camera_.cx) / camera_.fx),
                      static_cast<float>((p.y - camera_.cy) / camera_.fy));
  }
  for (size_t i = 0; i < n; ++i) {
    ray_x_[i] = rays[i].x;
    ray_y_[i] = rays[i].y;
  }
}

DepthRenderer::Rect DepthRenderer::projectedBounds(const Shape& s, const Eigen::Isometry3d& optical_T_world) const {
  const Rect full{0, 0, camera_.width, camera_.height};
  if (distorted_ || !culling_) return full;  // distortion bends straight edges; keep it simple and test every pixel
  const double hx = s.kind == Shape::Kind::kBox ? s.half_x : s.radius;
  const double hy = s.kind == Shape::Kind::kBox ? s.half_y : s.radius;
  const Eigen::Isometry3d optical_T_shape = optical_T_world * shapeInWorld(s);
  const double hz = (s.z_max - s.z_min) / 2;
  // The bounding box clipped by the near plane: its corners in front plus the points where its edges cross
  // the plane. Their projections bound the projection of the (convex) solid in view.
  constexpr double kNear = 1e-3;
  Eigen::Vector3d corner[8];
  for (int i = 0; i < 8; ++i)
    corner[i] = optical_T_shape * Eigen::Vector3d((i & 1) ? hx : -hx, (i & 2) ? hy : -hy, (i & 4) ? hz : -hz);
  double u_min = 1e18, u_max = -1e18, v_min = 1e18, v_max = -1e18;
  int used = 0;
  auto add = [&](const Eigen::Vector3d& p) {
    const double u = camera_.fx * p.x() / p.z() + camera_.cx, v = camera_.fy * p.y() / p.z() + camera_.cy;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
    ++used;
  };
  for (int i = 0; i < 8; ++i) {
    if (corner[i].z() >= kNear) add(corner[i]);
    for (int bit : {1, 2, 4}) {  // the three edges from corner i to a corner with one more bit set
      const int j = i | bit;
      if (j == i) continue;
      const double zi = corner[i].z() - kNear, zj = corner[j].z() - kNear;
      if ((zi < 0) != (zj < 0)) add(corner[i] + (corner[j] - corner[i]) * (zi / (zi - zj)));
    }
  }
  if (used == 0) return Rect{0, 0, 0, 0};
  // Points just in front of the camera project far outside the image: clamp before converting to int.
  u_min = std::clamp(u_min, -2.0, camera_.width + 2.0);
  u_max = std::clamp(u_max, -2.0, camera_.width + 2.0);
  v_min = std::clamp(v_min, -2.0, camera_.height + 2.0);
  v_max = std::clamp(v_max, -2.0, camera_.height + 2.0);
  Rect r;
  r.u0 = std::max(0, static_cast<int>(std::floor(u_min)) - 1);
  r.v0 = std::max(0, static_cast<int>(std::floor(v_min)) - 1);
  r.u1 = std::min(camera_.width, static_cast<int>(std::ceil(u_max)) + 2);
  r.v1 = std::min(camera_.height, static_cast<int>(std::ceil(v_max)) + 2);
  return r;
}

void DepthRenderer::render(const Shapes& shapes, const Eigen::Isometry3d& world_T_optical, IdealDepth& out,
                           double floor_z) const {
  const int w = camera_.width, h = camera_.height;
  const size_t n = static_cast<size_t>(w) * h;
  out.width = w;
  out.height = h;
  out.depth.assign(n, kInf);
  out.material.assign(n, Material::kNormal);
  out.label.assign(n, kNoHitLabel);
  const float max_depth = static_cast<float>(max_depth_);

  // Floor: world z of o + t d is floor_z at t = (floor_z - o_z) / (row 2 of R) . d.
  const Eigen::Matrix3d& rot = world_T_optical.linear();
  const float oz = static_cast<float>(world_T_optical.translation().z() - floor_z);
  const float r0 = static_cast<float>(rot(2, 0)), r1 = static_cast<float>(rot(2, 1)),
              r2 = static_cast<float>(rot(2, 2));
  for (size_t i = 0; i < n; ++i) {
    const float dz = r0 * ray_x_[i] + r1 * ray_y_[i] + r2;
    if (dz < -1e-6f) {
      const float t = -oz / dz;
      if (t > 0.0f && t < max_depth) {
        out.depth[i] = t;
        out.label[i] = kFloorLabel;
      }
    }
  }

  const Eigen::Isometry3d optical_T_world = world_T_optical.inverse();
  for (size_t k = 0; k < shapes.size(); ++k) {
    const Shape& s = shapes[k];
    const Rect r = projectedBounds(s, optical_T_world);
    if (r.u1 <= r.u0 || r.v1 <= r.v0) continue;
    // The ray in the shape's frame: o + t (M (x, y, 1)), with t the optical z because M is a rotation.
    const Eigen::Isometry3d shape_T_optical = shapeInWorld(s).inverse() * world_T_optical;
    const Eigen::Matrix3f m = shape_T_optical.linear().cast<float>();
    const Eigen::Vector3f o = shape_T_optical.translation().cast<float>();
    const float hz = static_cast<float>((s.z_max - s.z_min) / 2);
    const Eigen::Vector3f half(static_cast<float>(s.half_x), static_cast<float>(s.half_y), hz);
    const bool box = s.kind == Shape::Kind::kBox;
    const float radius = static_cast<float>(s.radius);
    for (int v = r.v0; v < r.v1; ++v) {
      for (int u = r.u0; u < r.u1; ++u) {
        const size_t i = static_cast<size_t>(v) * w + u;
        const Eigen::Vector3f d = m.col(0) * ray_x_[i] + m.col(1) * ray_y_[i] + m.col(2);
        const float t = box ? slabEntry(o, d, half) : cylinderEntry(o, d, radius, hz);
        if (t < out.depth[i] && t < max_depth) {
          out.depth[i] = t;
          out.material[i] = s.material;
          out.label[i] = static_cast<int>(k);
        }
      }
    }
  }
}

}  // namespace depth_polygon_nav::sim

#include "depth_polygon_nav/perception/depth_projection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
// x86-64 with GCC or Clang: the pixel loop is also built for AVX2 (see scanAvx2).
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define DPN_HAVE_AVX2 1
#define DPN_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define DPN_HAVE_AVX2 0
#define DPN_ALWAYS_INLINE inline
#endif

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

constexpr float kInf = std::numeric_limits<float>::infinity();

// The footprint keeps squared ranges (>= 0 or inf, never NaN) as their IEEE bits, which order as integers
// do: an integer min/max compiles to a SIMD min/max, where the compiler turns a float one into a branch
// around a masked store (NaN rules keep it from using minps).
constexpr int32_t kInfBits = 0x7f800000;
inline int32_t rangeBits(float r2) {
  int32_t b;
  std::memcpy(&b, &r2, sizeof b);
  return b;
}
inline float rangeOfBits(int32_t b) {
  float r2;
  std::memcpy(&r2, &b, sizeof r2);
  return r2;
}

/// What one frame's pixel loop reads and writes; the pose and the limits in float, as the loop computes.
struct ScanJob {
  const uint8_t* data;
  size_t step;
  int width, height;
  bool millimetres, separable;
  const float* ray_x;  ///< per column (separable) or per pixel
  const float* ray_y;  ///< per row (separable) or per pixel
  /// Separable: per column, the world direction of the column's ray at unit depth, R (x_u, 0, 0).
  const float *column_x, *column_y, *column_z;
  float r[9];  ///< world_R_optical, row-major
  float t[3];
  float min_r, max_r, h_min, h_max;
  Point2* points;  ///< room for every pixel
  /// Per column, as rangeBits: the largest squared horizontal range of a valid pixel on a sampled row, and
  /// the smallest of an in-band pixel.
  int32_t* far_sq;
  int32_t* obstacle_sq;
};

struct ScanCounts {
  size_t valid = 0, in_band = 0;
};

/// Pixels per block: the block's points and masks stay in L1 between the arithmetic pass and the compaction
/// that follows it.
constexpr int kBlock = 128;

/// Stream compaction: every point is stored at the write index, which then advances by the mask, so the
/// loop has no branch on the data; a rejected point is overwritten by the next kept one.
/// Groups of 8 with nothing to keep (floor, holes) are skipped: that test is on the group, where a row's
/// runs of floor and of obstacle make it predictable.
inline Point2* compactScalar(const float* xs, const float* ys, const int32_t* keep, int n, Point2* out) {
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    int32_t any = 0;
    for (int i = 0; i < 8; ++i) any |= keep[k + i];
    if (any == 0) continue;
    for (int i = k; i < k + 8; ++i) {
      *out = Point2(xs[i], ys[i]);
      out += keep[i];
    }
  }
  for (; k < n; ++k) {
    *out = Point2(xs[k], ys[k]);
    out += keep[k];
  }
  return out;
}

#if DPN_HAVE_AVX2
/// For each 8-bit keep mask, the lanes to keep, moved to the front (one byte per lane index).
constexpr std::array<uint64_t, 256> kCompactLanes = [] {
  std::array<uint64_t, 256> t{};
  for (int m = 0; m < 256; ++m) {
    int at = 0;
    for (int lane = 0; lane < 8; ++lane)
      if (m & (1 << lane)) t[m] |= static_cast<uint64_t>(lane) << (8 * at++);
  }
  return t;
}();

/// The same eight pixels at a time: the kept lanes are permuted to the front, widened to double (x, y)
/// pairs and stored as eight points, of which the first popcount(mask) stay.
__attribute__((target("avx2,popcnt"))) inline Point2* compactAvx2(const float* xs, const float* ys, const int32_t* keep,
                                                                  int n, Point2* out) {
  int k = 0;
  for (; k + 8 <= n; k += 8) {
    const __m256i lanes = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(keep + k));
    const int mask = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_slli_epi32(lanes, 31)));
    if (mask == 0) continue;
    const __m256i order = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(kCompactLanes[mask])));
    const __m256 x = _mm256_permutevar8x32_ps(_mm256_loadu_ps(xs + k), order);
    const __m256 y = _mm256_permutevar8x32_ps(_mm256_loadu_ps(ys + k), order);
    const __m256 lo = _mm256_unpacklo_ps(x, y);  // points 0 1 | 4 5 as (x, y) float pairs
    const __m256 hi = _mm256_unpackhi_ps(x, y);  // points 2 3 | 6 7
    double* d = out->data();
    _mm256_storeu_pd(d, _mm256_cvtps_pd(_mm256_castps256_ps128(lo)));
    _mm256_storeu_pd(d + 4, _mm256_cvtps_pd(_mm256_castps256_ps128(hi)));
    _mm256_storeu_pd(d + 8, _mm256_cvtps_pd(_mm256_extractf128_ps(lo, 1)));
    _mm256_storeu_pd(d + 12, _mm256_cvtps_pd(_mm256_extractf128_ps(hi, 1)));
    out += _mm_popcnt_u32(static_cast<unsigned>(mask));
  }
  return compactScalar(xs + k, ys + k, keep + k, n - k, out);
}
#endif

template <bool kAvx2>
DPN_ALWAYS_INLINE Point2* compact(const float* xs, const float* ys, const int32_t* keep, int n, Point2* out) {
#if DPN_HAVE_AVX2
  if constexpr (kAvx2) return compactAvx2(xs, ys, keep, n, out);
#endif
  return compactScalar(xs, ys, keep, n, out);
}

/// One image row. The arithmetic runs on every pixel of a block without a branch, so the compiler turns
/// it into SIMD code; its tests become masks: the validity of the depth (0 = no return, NaN fails every
/// comparison, inf the upper bound), the height band (eq. 3.14) and the footprint's per-column extremes.
/// The compaction then stores every pixel's point at the write index and advances the index by the mask,
/// so noise and holes (data the branch predictor cannot learn) cost no mispredictions.
template <bool kAvx2, bool kMillimetres, bool kSeparable, bool kSampleFar>
DPN_ALWAYS_INLINE void scanRow(const ScanJob& j, int v, Point2*& next, size_t& valid) {
  const uint8_t* row = j.data + static_cast<size_t>(v) * j.step;
  const size_t base = kSeparable ? 0 : static_cast<size_t>(v) * j.width;
  // A pinhole ray's world direction at unit depth, R (x_u, y_v, 1), is a column term (computed once per
  // frame: no multiply per pixel, and fewer constants than there are registers) plus a row term.
  // Locals, so the compiler sees that the stores below cannot change them.
  const float r00 = j.r[0], r01 = j.r[1], r02 = j.r[2], r10 = j.r[3], r11 = j.r[4], r12 = j.r[5];
  const float r20 = j.r[6], r21 = j.r[7], r22 = j.r[8], tx = j.t[0], ty = j.t[1], tz = j.t[2];
  const float min_r = j.min_r, max_r = j.max_r, h_min = j.h_min, h_max = j.h_max;
  const float ry = kSeparable ? j.ray_y[v] : 0.0f;
  const float row_x = r01 * ry + r02, row_y = r11 * ry + r12, row_z = r21 * ry + r22;
  alignas(32) float xs[kBlock], ys[kBlock];
  alignas(32) int32_t keep[kBlock];
  for (int u0 = 0; u0 < j.width; u0 += kBlock) {
    const int n = std::min(kBlock, j.width - u0);
    const uint8_t* src = row + (kMillimetres ? 2 : 4) * static_cast<size_t>(u0);
    const float* __restrict rx = j.ray_x + base + u0;
    const float* __restrict cx = kSeparable ? j.column_x + u0 : nullptr;
    const float* __restrict cy = kSeparable ? j.column_y + u0 : nullptr;
    const float* __restrict cz = kSeparable ? j.column_z + u0 : nullptr;
    const float* __restrict rys = kSeparable ? nullptr : j.ray_y + base + u0;
    int32_t* __restrict far_sq = j.far_sq + u0;
    int32_t* __restrict obstacle_sq = j.obstacle_sq + u0;
    uint32_t block_valid = 0, block_keep = 0;
    for (int k = 0; k < n; ++k) {
      float d;  // rows need not be aligned: memcpy is an unaligned load
      if constexpr (kMillimetres) {
        uint16_t raw;
        std::memcpy(&raw, src + 2 * k, 2);
        d = raw * 0.001f;
      } else {
        std::memcpy(&d, src + 4 * k, 4);
      }
      float dir_x, dir_y, dir_z;
      bool ok = true;
      if constexpr (kSeparable) {
        dir_x = cx[k] + row_x;
        dir_y = cy[k] + row_y;
        dir_z = cz[k] + row_z;
      } else {
        dir_x = r00 * rx[k] + (r01 * rys[k] + r02);
        dir_y = r10 * rx[k] + (r11 * rys[k] + r12);
        dir_z = r20 * rx[k] + (r21 * rys[k] + r22);
        ok = rx[k] == rx[k];  // NaN: the distortion could not be inverted at this pixel
      }
      // min_r is positive (frameJob), so this also drops 0, which is no return.
      const bool is_valid = ok & (d >= min_r) & (d <= max_r);
      const float x = d * dir_x + tx, y = d * dir_y + ty, z = d * dir_z + tz;  // eq. 3.13
      const bool in_band = is_valid & (z > h_min) & (z < h_max);
      // Horizontal range from the camera's ground point, from the rounded world point as the footprint
      // has always been computed.
      const float dx = x - tx, dy = y - ty;
      const int32_t r2_bits = rangeBits(dx * dx + dy * dy);
      // Masks and an unconditional store (a select against the stored value becomes a branch otherwise).
      const int32_t in_band_mask = -static_cast<int32_t>(in_band), valid_mask = -static_cast<int32_t>(is_valid);
      obstacle_sq[k] = std::min(obstacle_sq[k], (r2_bits & in_band_mask) | (kInfBits & ~in_band_mask));
      if constexpr (kSampleFar) far_sq[k] = std::max(far_sq[k], r2_bits & valid_mask);
      xs[k] = x;
      ys[k] = y;
      keep[k] = in_band;
      block_valid += is_valid;
      block_keep += in_band;
    }
    valid += block_valid;
    if (block_keep == 0) continue;  // a block of floor or holes: nothing to write
    next = compact<kAvx2>(xs, ys, keep, n, next);
  }
}

template <bool kAvx2, bool kMillimetres, bool kSeparable>
DPN_ALWAYS_INLINE ScanCounts scanRows(const ScanJob& j) {
  Point2* next = j.points;
  ScanCounts c;
  for (int v = 0; v < j.height; ++v) {
    // The farthest return of a column changes slowly from row to row: every 4th row is enough for it.
    if ((v & 3) == 0 || v == j.height - 1) {
      scanRow<kAvx2, kMillimetres, kSeparable, true>(j, v, next, c.valid);
    } else {
      scanRow<kAvx2, kMillimetres, kSeparable, false>(j, v, next, c.valid);
    }
  }
  c.in_band = static_cast<size_t>(next - j.points);
  return c;
}

template <bool kAvx2>
DPN_ALWAYS_INLINE ScanCounts scanFrame(const ScanJob& j) {
  if (j.millimetres) return j.separable ? scanRows<kAvx2, true, true>(j) : scanRows<kAvx2, true, false>(j);
  return j.separable ? scanRows<kAvx2, false, true>(j) : scanRows<kAvx2, false, false>(j);
}

// The same source compiled for the x86-64 baseline (SSE2, 4 floats a step) and for AVX2 (8 a step, and a
// permute for the compaction), chosen per projector from what the CPU has, so the package runs on any
// x86-64 and is not built with -march. Without FMA (not enabled) both round every operation alike and give
// the same points.
ScanCounts scanSse2(const ScanJob& j) { return scanFrame<false>(j); }
#if DPN_HAVE_AVX2
__attribute__((target("avx2,popcnt"))) ScanCounts scanAvx2(const ScanJob& j) { return scanFrame<true>(j); }
#endif

bool cpuHasAvx2() {
#if DPN_HAVE_AVX2
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
#else
  return false;
#endif
}

/// Bins in increasing bearing, dropping columns folded onto the bearing of one before. A pinhole camera's
/// columns come in decreasing bearing (u runs to the right), so that case is a reversal in place.
void sortByBearing(ViewFootprint& fp) {
  const std::vector<double>& b = fp.bearings;
  auto strictly = [&](auto before) {
    for (size_t i = 1; i < b.size(); ++i)
      if (!before(b[i - 1], b[i])) return false;
    return true;
  };
  if (strictly(std::less<double>())) return;
  if (strictly(std::greater<double>())) {
    std::reverse(fp.bearings.begin(), fp.bearings.end());
    std::reverse(fp.near.begin(), fp.near.end());
    std::reverse(fp.far.begin(), fp.far.end());
    return;
  }
  std::vector<size_t> order(b.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t k) { return b[i] < b[k]; });
  ViewFootprint sorted;
  for (size_t i : order) {
    if (!sorted.bearings.empty() && b[i] <= sorted.bearings.back()) continue;
    sorted.bearings.push_back(b[i]);
    sorted.near.push_back(fp.near[i]);
    sorted.far.push_back(fp.far[i]);
  }
  fp.bearings.swap(sorted.bearings);
  fp.near.swap(sorted.near);
  fp.far.swap(sorted.far);
}

/// Per-column scratch of a frame (footprint accumulators, column terms), kept per thread so project() stays
/// const and thread-safe and a frame allocates nothing; what is kept is bounded by the current image width.
struct ColumnWorkspace {
  std::vector<int32_t> far_sq, obstacle_sq;
  std::vector<float> x, y, z;  ///< a pinhole camera's column terms for this frame's pose
};

ColumnWorkspace& columnWorkspace(int width) {
  thread_local ColumnWorkspace ws;
  const size_t n = static_cast<size_t>(width);
  if (ws.far_sq.capacity() > 2 * n) ws = ColumnWorkspace();
  ws.far_sq.assign(n, 0);
  ws.obstacle_sq.assign(n, kInfBits);
  ws.x.resize(n);
  ws.y.resize(n);
  ws.z.resize(n);
  return ws;
}

/// The smallest float above 0 as this thread's comparisons see it: a subnormal one, unless subnormals compare as 0
/// (denormals-are-zero, which code built with fast-math may switch on), then the smallest normal one.
float smallestPositiveFloat() {
  volatile float tiny = std::numeric_limits<float>::denorm_min();
  return tiny > 0.0f ? tiny : std::numeric_limits<float>::min();
}

/// The pixel loop's view of a frame: the image, the rays, the pose and the limits in float, and where it
/// writes (room for every pixel's point, the frame's column workspace).
ScanJob frameJob(const DepthView& depth, const Eigen::Isometry3d& world_T_optical, const DepthProjectionParams& params,
                 const std::vector<float>& ray_x, const std::vector<float>& ray_y, bool separable, Point2* points,
                 ColumnWorkspace& columns) {
  ScanJob job;
  job.data = static_cast<const uint8_t*>(depth.data);
  job.step = depth.step;
  job.width = depth.width;
  job.height = depth.height;
  job.millimetres = depth.encoding == DepthView::Encoding::kMillimetres16U;
  job.separable = separable;
  job.ray_x = ray_x.data();
  job.ray_y = ray_y.data();
  const Eigen::Matrix3f R = world_T_optical.linear().cast<float>();
  for (int i = 0; i < 9; ++i) job.r[i] = R(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) job.t[i] = static_cast<float>(world_T_optical.translation()[i]);
  // At least the smallest positive float, so one comparison also drops 0 (no return): d >= it is d > 0 and
  // d >= min_range for every float d.
  job.min_r = std::max(static_cast<float>(params.min_range), smallestPositiveFloat());
  // Clamped so that an infinite 32FC1 depth stays invalid whatever max_range says.
  job.max_r = static_cast<float>(std::min(params.max_range, double(std::numeric_limits<float>::max())));
  job.h_min = static_cast<float>(params.h_min);
  job.h_max = static_cast<float>(params.h_max);
  job.points = points;
  job.far_sq = columns.far_sq.data();
  job.obstacle_sq = columns.obstacle_sq.data();
  if (separable) {
    for (int u = 0; u < depth.width; ++u) {
      columns.x[u] = job.r[0] * ray_x[u];
      columns.y[u] = job.r[3] * ray_x[u];
      columns.z[u] = job.r[6] * ray_x[u];
    }
  }
  job.column_x = columns.x.data();
  job.column_y = columns.y.data();
  job.column_z = columns.z.data();
  return job;
}

}  // namespace

DepthProjector::DepthProjector(const CameraModel& camera, const DepthProjectionParams& params)
    : camera_(camera), params_(params) {
  camera_.validate();
  params_.validate();
  const int width = camera_.width, height = camera_.height;
  const size_t n = static_cast<size_t>(width) * height;
  if (n > static_cast<size_t>(params_.max_image_pixels))
    throw InputError("camera of " + std::to_string(width) + "x" + std::to_string(height) +
                     " pixels is beyond max_image_pixels " + std::to_string(params_.max_image_pixels));
  avx2_ = cpuHasAvx2();

  // Footprint bins: groups of whole columns (bins <= width, so none is empty), each seen along its centre.
  const int bins = std::min(params_.footprint_columns, width);
  bin_begin_.assign(bins + 1, width);
  for (int u = width; u-- > 0;) bin_begin_[static_cast<long>(u) * bins / width] = u;
  const int cy = std::clamp(static_cast<int>(std::lround(camera_.cy)), 0, height - 1);
  auto centreColumn = [&](int b) { return std::min(width - 1, static_cast<int>((b + 0.5) * width / bins)); };
  footprint_columns_.resize(bins);

  if (!camera_.distorted()) {
    ray_x_.resize(width);
    ray_y_.resize(height);
    for (int u = 0; u < width; ++u) ray_x_[u] = static_cast<float>((u - camera_.cx) / camera_.fx);   // eq. 3.9 / Z
    for (int v = 0; v < height; ++v) ray_y_[v] = static_cast<float>((v - camera_.cy) / camera_.fy);  // eq. 3.10 / Z
    for (int u = 0; u < width; ++u) requireFinite(ray_x_[u], 0.0f, static_cast<size_t>(u));
    for (int v = 0; v < height; ++v) requireFinite(0.0f, ray_y_[v], static_cast<size_t>(v) * width);
    for (int b = 0; b < bins; ++b) {
      const float x = ray_x_[centreColumn(b)];
      footprint_columns_[b] = {Eigen::Vector3d(x, ray_y_[cy], 1.0), Eigen::Vector3d(x, ray_y_[height - 1], 1.0)};
    }
    return;
  }
  // Distorted lens: undo the distortion once per pixel, so each frame only scales the rays by depth.
  std::vector<cv::Point2f> pixels(n), rays;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) pixels[static_cast<size_t>(v) * width + u] = cv::Point2f(u, v);
  cv::Matx33d K(camera_.fx, 0, camera_.cx, 0, camera_.fy, camera_.cy, 0, 0, 1);
  cv::undistortPoints(pixels, rays, K, camera_.D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 1e-9));
  ray_x_.resize(n);
  ray_y_.resize(n);
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector2d ray(rays[i].x, rays[i].y);
    const bool ok = refineRay(camera_, Eigen::Vector2d(pixels[i].x, pixels[i].y), ray);
    ray_x_[i] = ok ? static_cast<float>(ray.x()) : kNaN;
    ray_y_[i] = ok ? static_cast<float>(ray.y()) : kNaN;
    if (ok) requireFinite(ray_x_[i], ray_y_[i], i);
  }
  // The footprint needs a direction even where the inversion failed: OpenCV's estimate, never a point.
  auto footprintRay = [&](int u, int v) {
    const size_t i = static_cast<size_t>(v) * width + u;
    const bool ok = ray_x_[i] == ray_x_[i];
    const float x = ok ? ray_x_[i] : rays[i].x, y = ok ? ray_y_[i] : rays[i].y;
    requireFinite(x, y, i);
    return Eigen::Vector3d(x, y, 1.0);
  };
  for (int b = 0; b < bins; ++b)
    footprint_columns_[b] = {footprintRay(centreColumn(b), cy), footprintRay(centreColumn(b), height - 1)};
}

void DepthProjector::requireFinite(float ray_x, float ray_y, size_t pixel) const {
  // A valid but extreme K (a focal length of 1e-320 px) or distortion can give rays beyond float's range.
  if (!std::isfinite(ray_x) || !std::isfinite(ray_y))
    throw InputError("camera intrinsics give a non-finite ray at pixel " + std::to_string(pixel % camera_.width) + "," +
                     std::to_string(pixel / camera_.width));
}

bool DepthProjector::ray(int u, int v, Eigen::Vector2d& out) const {
  if (u < 0 || v < 0 || u >= camera_.width || v >= camera_.height) return false;
  if (!camera_.distorted()) {
    out = Eigen::Vector2d(ray_x_[u], ray_y_[v]);
    return true;
  }
  const size_t i = static_cast<size_t>(v) * camera_.width + u;
  out = Eigen::Vector2d(ray_x_[i], ray_y_[i]);
  return std::isfinite(out.x());
}

ProjectionResult DepthProjector::project(const DepthView& depth, const Eigen::Isometry3d& world_T_optical) const {
  ProjectionResult out;
  project(depth, world_T_optical, out);
  return out;
}

void DepthProjector::checkFrame(const DepthView& depth, const Eigen::Isometry3d& world_T_optical) const {
  if (depth.width != camera_.width || depth.height != camera_.height)
    throw InputError("depth image is " + std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                     " but the camera info says " + std::to_string(camera_.width) + "x" +
                     std::to_string(camera_.height));
  const size_t pixel_bytes = depth.encoding == DepthView::Encoding::kMillimetres16U ? 2 : 4;
  if (depth.data == nullptr || depth.step < pixel_bytes * depth.width)
    throw InputError("depth image row step " + std::to_string(depth.step) + " is shorter than its width");
  // The pixel loop works in float: a pose beyond its range would turn into infinite points.
  if (!world_T_optical.matrix().allFinite() || !world_T_optical.matrix().cast<float>().allFinite())
    throw InputError("camera pose is not finite");
}

void DepthProjector::project(const DepthView& depth, const Eigen::Isometry3d& world_T_optical,
                             ProjectionResult& out) const {
  checkFrame(depth, world_T_optical);
  out.counts = ProjectionCounts();
  out.counts.pixels = static_cast<size_t>(depth.width) * depth.height;
  // Storage a much larger earlier frame left behind is given back, so the reused buffer stays bounded.
  if (out.points.capacity() > 2 * out.counts.pixels) Points2().swap(out.points);
  // Room for every pixel, written through a pointer and cut to size at the end; Eigen's default
  // constructor does nothing, so this costs no pass over the memory, and a reused `out` allocates once.
  out.points.resize(out.counts.pixels);
  ColumnWorkspace& columns = columnWorkspace(depth.width);
  const ScanJob job =
      frameJob(depth, world_T_optical, params_, ray_x_, ray_y_, !camera_.distorted(), out.points.data(), columns);
#if DPN_HAVE_AVX2
  const ScanCounts counts = avx2_ ? scanAvx2(job) : scanSse2(job);
#else
  const ScanCounts counts = scanSse2(job);
#endif
  out.points.resize(counts.in_band);
  out.counts.valid = counts.valid;
  out.counts.in_band = counts.in_band;
  traceFootprint(world_T_optical, columns.far_sq.data(), columns.obstacle_sq.data(), out.footprint);
}

void DepthProjector::traceFootprint(const Eigen::Isometry3d& world_T_optical, const int32_t* far_sq_bits,
                                    const int32_t* obstacle_sq_bits, ViewFootprint& fp) const {
  // Bearing of each bin: its centre column's optical ray (at the principal row) projected on the ground.
  // The footprint's vectors keep their storage from frame to frame.
  fp.apex = Point2(world_T_optical.translation().x(), world_T_optical.translation().y());
  fp.centre_bearing = 0.0;
  fp.bearings.clear();
  fp.near.clear();
  fp.far.clear();
  const Eigen::Matrix3d& R_d = world_T_optical.linear();
  const Eigen::Vector3d axis = R_d.col(2);
  if (std::hypot(axis.x(), axis.y()) < 1e-6) return;  // looking straight down: no bearing to speak of
  fp.centre_bearing = std::atan2(axis.y(), axis.x());
  const double origin_z = world_T_optical.translation().z();
  for (size_t b = 0; b + 1 < bin_begin_.size(); ++b) {
    const auto first = bin_begin_[b], last = bin_begin_[b + 1];
    const Eigen::Vector3d centre = R_d * footprint_columns_[b].centre;
    fp.bearings.push_back(wrapAngle(std::atan2(centre.y(), centre.x()) - fp.centre_bearing));
    fp.near.push_back(nearEnd(R_d * footprint_columns_[b].low, origin_z));
    fp.far.push_back(farEnd(rangeOfBits(*std::max_element(far_sq_bits + first, far_sq_bits + last)),
                            rangeOfBits(*std::min_element(obstacle_sq_bits + first, obstacle_sq_bits + last))));
  }
  sortByBearing(fp);
}

double DepthProjector::nearEnd(const Eigen::Vector3d& low, double origin_z) const {
  // Where the column's lowest ray comes down to h_min. Nearer than that, a low obstacle would pass under the
  // view, so stored points there were not re-observed.
  double near = 0.0;
  if (origin_z > params_.h_min) {
    near = low.z() < 0 ? (params_.h_min - origin_z) / low.z() * std::hypot(low.x(), low.y())
                       : std::numeric_limits<double>::infinity();
  }
  return std::max(near, params_.min_range * std::hypot(low.x(), low.y()) / low.norm());
}

double DepthProjector::farEnd(float far_sq, float obstacle_sq) const {
  // The margin lets a re-observed surface replace its own earlier, slightly noisier points.
  double far = far_sq > 0.0f ? std::sqrt(far_sq) + params_.footprint_margin : 0.0;
  if (obstacle_sq < kInf) far = std::min(far, std::sqrt(obstacle_sq) + params_.footprint_margin);
  return far;
}

}  // namespace depth_polygon_nav

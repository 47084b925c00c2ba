// What the fuzz harnesses share: a reader that turns libFuzzer's bytes into bounded values (never running out:
// an exhausted input reads as zeros), generators for the point sets and polygons the stages meet at their
// worst, and the one rule for outcomes: a documented refusal (InputError, ParameterError, FileError) is fine,
// anything else escaping, or a broken promise reported through fuzzFail(), is a crash.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t remaining() const { return size_ - pos_; }
  uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | byte();
    return v;
  }
  bool flag() { return byte() & 1; }
  /// An integer in [lo, hi].
  int range(int lo, int hi) { return lo + static_cast<int>(u32() % static_cast<uint32_t>(hi - lo + 1)); }
  /// A value in [lo, hi], 2^16 steps apart, so equal values (duplicates, collinear points) are common.
  double real(double lo, double hi) { return lo + (hi - lo) * ((byte() << 8) | byte()) / 65535.0; }
  /// Mostly real(lo, hi); sometimes a value stages must refuse or survive (0, -0, inf, nan, extremes).
  double nasty(double lo, double hi) {
    static const double kSpecial[] = {0.0,
                                      -0.0,
                                      std::numeric_limits<double>::infinity(),
                                      -std::numeric_limits<double>::infinity(),
                                      std::nan(""),
                                      std::numeric_limits<double>::denorm_min(),
                                      1e-300,
                                      -1e-300,
                                      1e300,
                                      -1e300,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::lowest()};
    const uint8_t pick = byte();
    if (pick < 240) return real(lo, hi);
    return kSpecial[pick % (sizeof(kSpecial) / sizeof(kSpecial[0]))];
  }
  /// Everything not read yet.
  std::string rest() {
    std::string s(reinterpret_cast<const char*>(data_ + pos_), remaining());
    pos_ = size_;
    return s;
  }
  const uint8_t* restData() const { return data_ + pos_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

/// Up to max_points points: clumps on a coarse grid (duplicates, collinear runs), repeats of the previous point,
/// scattered values and now and then a non-finite or extreme one; scaled by a tiny, unit or huge factor.
inline Points2 fuzzPoints(FuzzInput& in, int max_points) {
  const int n = in.range(0, max_points);
  static const double kScales[] = {1.0, 1.0, 1.0, 1e-6, 1e4};
  const double scale = kScales[in.byte() % 5];
  Points2 points;
  points.reserve(n);
  for (int i = 0; i < n; ++i) {
    const uint8_t mode = in.byte() % 8;
    if (mode == 0 && !points.empty()) {
      points.push_back(points.back());
    } else if (mode < 4) {
      points.emplace_back(scale * in.range(-8, 8) * 0.25, scale * in.range(-8, 8) * 0.25);
    } else if (mode < 7) {
      points.emplace_back(scale * in.real(-4, 4), scale * in.real(-4, 4));
    } else {
      points.emplace_back(in.nasty(-4, 4), in.nasty(-4, 4));
    }
  }
  return points;
}

/// A printable reason a harness gives up: the fuzzer sees an abort, the corpus regression test a failure.
[[noreturn]] inline void fuzzFail(const std::string& what) {
#ifdef DPN_FUZZ_REGRESSION
  throw std::logic_error(what);
#else
  std::fprintf(stderr, "fuzz check failed: %s\n", what.c_str());
  std::abort();
#endif
}

/// Runs f; the refusals a stage documents are an outcome, not a finding.
template <class F>
void allowRefusal(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const ParameterError&) {
  } catch (const io::FileError&) {
  }
}

}  // namespace depth_polygon_nav::fuzz

#include "depth_polygon_nav/common/cpu_time.hpp"

#include <time.h>

#include <chrono>

namespace depth_polygon_nav {

namespace {
constexpr size_t kMaxSamples = 64;

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
thread_local const CpuAccount* open_account = nullptr;  // the innermost open scope's account on this thread
}  // namespace

double threadCpuSeconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0.0;  // Linux always has it; 0 counts nothing
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

CpuAccount::Scope::Scope(CpuAccount& account)
    : account_(account), outer_(open_account), nested_(open_account == &account), frames_(0), start_(0.0) {
  if (nested_) return;
  open_account = &account;
  frames_ = account.frames();
  start_ = threadCpuSeconds();
}

CpuAccount::Scope::~Scope() {
  if (nested_) return;
  account_.close(threadCpuSeconds() - start_, frames_);
  open_account = outer_;
}

CpuAccount::CpuAccount() { samples_.emplace_back(steadySeconds(), 0.0); }

void CpuAccount::frameDone() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++frames_;
}

uint64_t CpuAccount::frames() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_;
}

void CpuAccount::close(double seconds, uint64_t frames_at_open) {
  if (!(seconds > 0.0)) seconds = 0.0;  // a clock read that failed
  std::lock_guard<std::mutex> lock(mutex_);
  total_ += seconds;
  pending_ += seconds;
  if (frames_ != frames_at_open) {
    last_frame_ms_ = 1000.0 * pending_;
    pending_ = 0.0;
  }
}

double CpuAccount::totalSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

double CpuAccount::lastFrameMs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_frame_ms_;
}

double CpuAccount::load(double window) {
  const double now = steadySeconds();
  std::lock_guard<std::mutex> lock(mutex_);
  // Keep the newest sample at least `window` old as the start, so the share spans a full window once there is one.
  while (samples_.size() > 1 && now - samples_[1].first >= window) samples_.pop_front();
  const auto [since, total_then] = samples_.front();
  samples_.emplace_back(now, total_);
  if (samples_.size() > kMaxSamples) samples_.pop_front();  // reports forced in a burst
  const double wall = now - since;
  return wall > 0.0 ? (total_ - total_then) / wall : 0.0;
}

}  // namespace depth_polygon_nav

// The CPU time a stage costs. The nodelets share one process, so a process clock would mix their costs: each
// stage measures the calling thread's CPU clock (CLOCK_THREAD_CPUTIME_ID) around its own callbacks. Time the
// thread spends waiting (a lock, a sleep, I/O) is not CPU time and is not counted.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>
#include <utility>

namespace depth_polygon_nav {

/// CPU seconds the calling thread has used since it started.
double threadCpuSeconds();

/// The sum of a stage's measured scopes, per processed input and per second of wall time. Thread-safe.
class CpuAccount {
 public:
  /// Counts the calling thread's CPU time from construction to destruction into an account. A scope opened
  /// while the same thread already has one open on the same account counts nothing (the outer one counts it).
  class Scope {
   public:
    explicit Scope(CpuAccount& account);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    CpuAccount& account_;
    const CpuAccount* outer_;  // the thread's open account before this scope
    bool nested_;
    uint64_t frames_;  // inputs finished when the scope opened
    double start_;
  };

  CpuAccount();

  /// One input finished (call it inside a scope). The CPU of the scope it finished in, and of the scopes closed
  /// since the input before (inputs that waited or were dropped), becomes the last frame's CPU time.
  void frameDone();

  /// CPU seconds of every closed scope.
  double totalSeconds() const;
  /// CPU milliseconds of the last finished input; negative before the first.
  double lastFrameMs() const;
  /// CPU seconds per wall second (1 = one core busy) over about the last `window` seconds: from the oldest
  /// call to load() within the window (or the account's creation) to now.
  double load(double window = 5.0);

 private:
  void close(double seconds, uint64_t frames_at_open);
  uint64_t frames() const;

  mutable std::mutex mutex_;
  uint64_t frames_ = 0;
  double total_ = 0.0;
  double pending_ = 0.0;  // CPU of the scopes closed since the last input finished
  double last_frame_ms_ = -1.0;
  std::deque<std::pair<double, double>> samples_;  // (steady seconds, total_) at creation and at each load()
};

}  // namespace depth_polygon_nav

// The CPU accounting behind the nodelets' "CPU load" and "last CPU time" diagnostics.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "depth_polygon_nav/common/cpu_time.hpp"

using namespace depth_polygon_nav;

namespace {

// Spins the CPU for about `seconds` of this thread's CPU time.
double busy(double seconds) {
  const double until = threadCpuSeconds() + seconds;
  volatile double x = 1.0;
  while (threadCpuSeconds() < until)
    for (int i = 0; i < 1000; ++i) x = std::sqrt(x + 1.0);
  return x;
}

}  // namespace

TEST(CpuTime, ThreadClockAdvancesWithWorkNotWithSleep) {
  const double t0 = threadCpuSeconds();
  busy(0.02);
  const double t1 = threadCpuSeconds();
  EXPECT_GE(t1 - t0, 0.02);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_LT(threadCpuSeconds() - t1, 0.005);
}

TEST(CpuTime, ScopeCountsBusyWorkCloseToTheThreadClock) {
  CpuAccount account;
  const double t0 = threadCpuSeconds();
  {
    const CpuAccount::Scope scope(account);
    busy(0.03);
  }
  const double spent = threadCpuSeconds() - t0;
  EXPECT_GE(account.totalSeconds(), 0.03);
  EXPECT_LE(account.totalSeconds(), spent);
  EXPECT_NEAR(account.totalSeconds(), spent, 0.002);
}

TEST(CpuTime, IdleWaitInsideAScopeIsNotCounted) {
  CpuAccount account;
  {
    const CpuAccount::Scope scope(account);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_GE(account.totalSeconds(), 0.0);
  EXPECT_LT(account.totalSeconds(), 0.01);
}

TEST(CpuTime, WorkOutsideScopesIsNotCounted) {
  CpuAccount account;
  busy(0.02);
  EXPECT_EQ(account.totalSeconds(), 0.0);
  EXPECT_LT(account.lastFrameMs(), 0.0);  // no input finished yet
}

TEST(CpuTime, NestedScopesOfOneAccountCountOnce) {
  CpuAccount account;
  const double t0 = threadCpuSeconds();
  {
    const CpuAccount::Scope outer(account);
    busy(0.01);
    {
      const CpuAccount::Scope inner(account);
      busy(0.01);
    }
  }
  EXPECT_NEAR(account.totalSeconds(), threadCpuSeconds() - t0, 0.002);
}

TEST(CpuTime, LastFrameIsTheCpuSinceTheInputBefore) {
  CpuAccount account;
  {
    const CpuAccount::Scope waiting(account);  // a message queued for its transform: no input finished
    busy(0.01);
  }
  EXPECT_LT(account.lastFrameMs(), 0.0);
  {
    const CpuAccount::Scope finishing(account);
    busy(0.02);
    account.frameDone();
  }
  EXPECT_GE(account.lastFrameMs(), 30.0);
  EXPECT_NEAR(account.lastFrameMs(), 1000.0 * account.totalSeconds(), 1e-9);
  {
    const CpuAccount::Scope next(account);
    busy(0.005);
    account.frameDone();
  }
  EXPECT_GE(account.lastFrameMs(), 5.0);
  EXPECT_LT(account.lastFrameMs(), 20.0);
}

TEST(CpuTime, EachThreadCountsOnlyItsOwnCpu) {
  CpuAccount account;
  std::thread other([&] {
    const CpuAccount::Scope scope(account);
    std::this_thread::sleep_for(std::chrono::milliseconds(60));  // waits while this thread works
  });
  busy(0.04);  // outside any scope
  other.join();
  EXPECT_LT(account.totalSeconds(), 0.01);
}

TEST(CpuTime, LoadIsCpuPerWallSecond) {
  CpuAccount account;
  const auto t0 = std::chrono::steady_clock::now();
  {
    const CpuAccount::Scope scope(account);
    busy(0.05);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const double load = account.load(5.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(std::isfinite(load));
  EXPECT_GT(load, 0.0);
  EXPECT_LE(load, account.totalSeconds() / wall * 1.05 + 1e-3);  // over at least the wall time measured here
  EXPECT_GE(load, account.totalSeconds() / (wall + 0.05));
  // Nothing measured since: the next window shows (almost) nothing once it no longer spans the busy work.
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_LT(account.load(0.05), 0.05);
}

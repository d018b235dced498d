// ThreadGovernor (src/app/thread_governor.hpp): the thread count of sph-render's steps,
// following the load. Driven here by step times made up for each case (a quiet machine
// where more threads are faster, a busy core where one thread fewer is faster, the load
// going away), so each decision is checked exactly; bench/under-load.sh measures it on a
// real machine.
#include "app/thread_governor.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace {

using sph::app::ThreadGovernor;

// Runs `steps` steps whose time is time_of(threads) and returns how many ran on each count
// (index = threads).
std::vector<int> drive(ThreadGovernor& g, int steps, const std::function<double(int)>& time_of,
                       int max_threads) {
  std::vector<int> count(static_cast<std::size_t>(max_threads + 1), 0);
  for (int k = 0; k < steps; ++k) {
    const int t = g.threads();
    EXPECT_GE(t, 1);
    EXPECT_LE(t, max_threads);
    ++count[static_cast<std::size_t>(t)];
    g.record(time_of(t));
  }
  return count;
}

// Quiet: 2 threads take 0.55 of one thread's time. The count stays 2, and the probes on one
// thread become rare (the period doubles): under 1.5 % of 5000 steps.
TEST(ThreadGovernor, QuietMachineKeepsAllThreadsAndProbesRarely) {
  ThreadGovernor g(2, true);
  const auto count = drive(
      g, 5000, [](int t) { return t == 2 ? 0.55 : 1.0; }, 2);
  EXPECT_EQ(g.current(), 2);
  EXPECT_EQ(g.changes(), 0);
  EXPECT_GT(count[1], 0);             // it did look
  EXPECT_LT(count[1], 0.015 * 5000);  // and rarely
}

// A busy core: 2 threads are slower than 1 (1.1 against 1.0). The count drops to 1 within
// the first probe, and most steps run on 1.
TEST(ThreadGovernor, BusyCoreMovesToOneThreadFewer) {
  ThreadGovernor g(2, true);
  const auto count = drive(
      g, 2000, [](int t) { return t == 2 ? 1.1 : 1.0; }, 2);
  EXPECT_EQ(g.current(), 1);
  EXPECT_EQ(g.changes(), 1);
  EXPECT_LT(count[2], 70);  // the first window and the probes up that lose
}

// The load goes away after 500 steps: a probe up finds 2 threads faster again.
TEST(ThreadGovernor, ComesBackUpWhenTheLoadGoes) {
  ThreadGovernor g(2, true);
  int step = 0;
  drive(
      g, 2000, [&](int t) { return ++step < 500 ? (t == 2 ? 1.1 : 1.0) : (t == 2 ? 0.55 : 1.0); },
      2);
  EXPECT_EQ(g.current(), 2);
  EXPECT_EQ(g.changes(), 2);
}

// Load arrives after 1000 quiet steps, long after the early probe: the steps' time rises,
// and that starts a probe at once rather than at the next period (up to 1280 steps).
TEST(ThreadGovernor, ProbesAsSoonAsTheLoadArrives) {
  ThreadGovernor g(2, true);
  int step = 0, moved_at = -1;
  for (; step < 1200; ++step) {
    const int t = g.threads();
    const bool busy = step >= 1000;
    g.record(busy ? (t == 2 ? 1.1 : 1.0) : (t == 2 ? 0.55 : 1.0));
    if (moved_at < 0 && g.changes() == 1) moved_at = step;
  }
  EXPECT_EQ(g.current(), 1);
  EXPECT_GE(moved_at, 1000);
  EXPECT_LE(moved_at, 1000 + ThreadGovernor::kWindow + ThreadGovernor::kProbeSteps);
}

// Eight threads, three cores busy: the time is lowest at 5 threads; the count walks down
// one at a time to 5 and stays there (neither 4 nor 6 is 3 % faster).
TEST(ThreadGovernor, WalksDownOneAtATimeToTheFastestCount) {
  ThreadGovernor g(8, true);
  const auto time_of = [](int t) { return t <= 5 ? 1.0 / t : 1.0 / 5 + 0.05 * (t - 5); };
  drive(g, 4000, time_of, 8);
  EXPECT_EQ(g.current(), 5);
  EXPECT_EQ(g.changes(), 3);
}

// Within the margin (2 % faster) is noise: no change.
TEST(ThreadGovernor, SmallDifferencesChangeNothing) {
  ThreadGovernor g(2, true);
  drive(
      g, 3000, [](int t) { return t == 2 ? 1.0 : 0.98; }, 2);
  EXPECT_EQ(g.current(), 2);
  EXPECT_EQ(g.changes(), 0);
}

// A probe's first step is not counted: there the data moves to the other core's cache, and
// it can be many times slower. Busy core (2 threads 1.1, 1 thread 1.0), the first step on a
// new count 10: counted, it would hide that 1 thread is faster.
TEST(ThreadGovernor, AProbesFirstStepIsNotCounted) {
  ThreadGovernor g(2, true);
  int previous = 2;
  drive(
      g, 1000,
      [&](int t) {
        const bool first = t != previous;
        previous = t;
        return first ? 10.0 : (t == 2 ? 1.1 : 1.0);
      },
      2);
  EXPECT_EQ(g.current(), 1);
  EXPECT_EQ(g.changes(), 1);
}

// The steps at the count in use are judged by their median: one slow step in five (a frame
// written, a page fault) on a quiet machine moves nothing. Their mean, 1.44, would lose to
// one thread's 1.0.
TEST(ThreadGovernor, ASlowStepInTheWindowDoesNotDecide) {
  ThreadGovernor g(2, true);
  int step = 0;
  drive(
      g, 3000, [&](int t) { return t == 1 ? 1.0 : (++step % 5 == 0 ? 5.0 : 0.55); }, 2);
  EXPECT_EQ(g.current(), 2);
  EXPECT_EQ(g.changes(), 0);
}

// --fixed-threads, or one thread: never anything but the full count.
TEST(ThreadGovernor, DisabledOrSingleThreadNeverChanges) {
  for (const auto& [threads, enabled] : {std::pair{2, false}, std::pair{1, true}}) {
    ThreadGovernor g(threads, enabled);
    const auto count = drive(
        g, 1000, [](int t) { return t == 1 ? 0.1 : 1.0; }, threads);
    EXPECT_EQ(count[static_cast<std::size_t>(threads)], 1000);
    EXPECT_EQ(g.changes(), 0);
  }
}

}  // namespace

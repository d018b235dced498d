#pragma once
/// \file thread_governor.hpp
/// The thread count of a run's steps, following the load (docs/PERFORMANCE.md "Under
/// load"). A parallel loop is as slow as its slowest thread: when another process takes
/// part of a core, the thread on it holds the others at every barrier, and two threads can
/// be slower than one. The governor times the steps, and at times runs a few steps (a
/// probe) on one thread fewer than it uses (below the full count, one fewer and one more
/// in turn); it keeps the count whose steps were faster. Results are bit-identical for any
/// thread count (tests/determinism_test.cpp), so this changes the speed only.
///
/// When it probes: once early (after kFirstPeriod steps, so that a run started on a busy
/// machine moves soon); whenever the median of the last kWindow steps is kRise slower than
/// the best such median since the count last changed (load arrived); and otherwise after a
/// period that doubles after each probe that keeps the count, from kQuietPeriod (after the
/// first probe) or kMovedPeriod (after a change) up to kLongestPeriod steps. On a quiet
/// machine a probe of kProbeSteps steps on one thread fewer costs about kProbeSteps /
/// period of the run: 1 to 2 % of its first 200 steps, under 0.5 % after the first 1000.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

namespace sph::app {

class ThreadGovernor {
 public:
  static constexpr int kWindow = 5;         ///< the recent steps at the count in use
  static constexpr int kProbeSteps = 3;     ///< a probe's steps; its first is not counted
  static constexpr int kFirstPeriod = 10;   ///< steps before the first probe
  static constexpr int kQuietPeriod = 160;  ///< after a first probe that kept the count
  static constexpr int kMovedPeriod = 40;   ///< after a change
  static constexpr int kLongestPeriod = 1280;
  static constexpr double kMargin = 0.97;  ///< a probe wins when it is 3 % faster
  static constexpr double kRise = 1.15;    ///< a window 15 % slower than the best: probe

  /// `max_threads` (>= 1) threads at most; `enabled` false keeps max_threads throughout.
  ThreadGovernor(int max_threads, bool enabled)
      : max_(std::max(max_threads, 1)), enabled_(enabled && max_ > 1), current_(max_) {}

  /// The thread count for the next step.
  int threads() const { return probing_ ? probe_ : current_; }

  /// The step just run took `seconds` (wall) on threads() threads.
  void record(double seconds) {
    if (!enabled_) return;
    if (probing_) {
      if (++probe_done_ > 1) probe_time_[static_cast<std::size_t>(probe_done_ - 2)] = seconds;
      if (probe_done_ == kProbeSteps) finish_probe();
      return;
    }
    window_[static_cast<std::size_t>(filled_ % kWindow)] = seconds;
    ++filled_;
    --countdown_;
    if (filled_ < kWindow) return;
    const double usual = window_median();
    best_ = std::min(best_, usual);
    if (countdown_ <= 0 || usual > kRise * best_) start_probe();
  }

  /// Whether the count may change (not --fixed-threads, more than one thread).
  bool enabled() const { return enabled_; }
  /// The count in use (not a probe's).
  int current() const { return current_; }
  /// How many times the count in use changed.
  int changes() const { return changes_; }

 private:
  double window_median() const {
    std::array<double, kWindow> w = window_;
    std::nth_element(w.begin(), w.begin() + kWindow / 2, w.end());
    return w[kWindow / 2];
  }

  void start_probe() {
    // Down from the full count; from fewer, up and down in turn (the load may have gone).
    const bool can_down = current_ > 1, can_up = current_ < max_;
    const bool up = can_up && (!can_down || next_up_);
    next_up_ = !up;
    probe_ = up ? current_ + 1 : current_ - 1;
    usual_ = window_median();
    probing_ = true;
    probe_done_ = 0;
  }

  void finish_probe() {
    probing_ = false;
    std::array<double, kProbeSteps - 1> probe = probe_time_;
    std::sort(probe.begin(), probe.end());
    const double probed = probe.back();  // the slowest of the counted steps: cautious
    if (probed < kMargin * usual_) {
      next_up_ = probe_ < current_;  // after a move down, look up first
      current_ = probe_;
      ++changes_;
      filled_ = 0;
      best_ = std::numeric_limits<double>::infinity();
      period_ = kMovedPeriod;
    } else {
      period_ = first_ ? kQuietPeriod : std::min(2 * period_, kLongestPeriod);
      // The window stays: a load-rise trigger then compares with the same best, and a
      // count that lost stays the count (the rise was not the threads' to cure).
      best_ = usual_;
    }
    first_ = false;
    countdown_ = period_;
  }

  int max_;
  bool enabled_;
  int current_;
  int probe_ = 0;
  bool probing_ = false;
  bool first_ = true;
  int probe_done_ = 0;
  bool next_up_ = false;  ///< below the full count, probes go up and down in turn
  int changes_ = 0;
  int period_ = kFirstPeriod;
  int countdown_ = kFirstPeriod;
  std::int64_t filled_ = 0;
  double best_ = std::numeric_limits<double>::infinity();
  double usual_ = 0.0;  ///< the window's median when the probe started
  std::array<double, kWindow> window_{};
  std::array<double, kProbeSteps - 1> probe_time_{};
};

}  // namespace sph::app

#pragma once
/// \file frame_schedule.hpp
/// When to draw frames: frame k is due once the simulated time reaches t0 + k / fps.

#include <cstdint>

namespace sph::render {

/// Fixed frame cadence in simulated time. Typical use after each step:
///   if (schedule.due(t)) { schedule.advance_past(t); draw frame schedule.next_index() - 1; }
/// (a step that spans several frame times skips them: the slots are counted, not drawn),
/// or, to draw the same state once per slot, while (schedule.due(t)) { draw; advance(); }.
/// Frame indices are 64-bit and stop at max_index: no input makes a loop over slots
/// unbounded or the counter overflow, and advance_past is O(1) in the slots it skips.
class FrameSchedule {
 public:
  /// The last slot: at most 2^53 frames (k / fps is exact in k up to there); once
  /// next_index() reaches it no frame is due any more.
  static constexpr std::int64_t max_index = std::int64_t{1} << 53;

  /// `fps`: frames per unit of simulated time [1/time], > 0 and finite
  /// (std::invalid_argument otherwise); `t0`: time of frame 0 [time].
  explicit FrameSchedule(double fps, double t0 = 0.0);

  /// Whether frame next_index() is due at time t [time]: t >= t0 + k / fps, with a
  /// tolerance of 1e-9 frame periods so that a step landing on k / fps after rounding counts;
  /// never once next_index() is max_index.
  bool due(double t) const { return next_ < max_index && due_at(next_, t); }
  /// The index of the next frame to draw (0 before any frame).
  std::int64_t next_index() const { return next_; }
  /// The simulated time of frame k [time].
  double time_of(std::int64_t k) const;
  /// Marks frame next_index() as drawn (none past max_index).
  void advance() {
    if (next_ < max_index) ++next_;
  }
  /// Marks every frame due at time t as passed: next_index() becomes the first frame not due
  /// at t (the index `while (due(t)) advance();` reaches), found by bisection in at most 54
  /// tests of the due rule whatever the number of slots skipped.
  void advance_past(double t);
  /// Continues a schedule from slot `next_index` (clamped to [0, max_index]), as saved from
  /// next_index() by a run that is resumed.
  void resume_at(std::int64_t next_index);
  double fps() const { return fps_; }

 private:
  bool due_at(std::int64_t k, double t) const;

  double fps_;
  double t0_;
  std::int64_t next_ = 0;
};

}  // namespace sph::render

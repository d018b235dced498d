#include "render/frame_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sph::render {

FrameSchedule::FrameSchedule(double fps, double t0) : fps_(fps), t0_(t0) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::invalid_argument("FrameSchedule: fps must be positive and finite");
  }
}

double FrameSchedule::time_of(std::int64_t k) const {
  return t0_ + static_cast<double>(k) / fps_;
}

bool FrameSchedule::due_at(std::int64_t k, double t) const {
  return t >= time_of(k) - 1e-9 / fps_;
}

void FrameSchedule::advance_past(double t) {
  if (!due(t)) return;
  // time_of(k) never decreases as k grows (k <= 2^53 converts exactly; division and sum
  // round monotonically), so the slots due at t are one run [next_, first): bisect for it.
  std::int64_t due_slot = next_, first = max_index;  // due_at(due_slot), !due_at(first) or cap
  if (due_at(first, t)) {
    next_ = max_index;
    return;
  }
  while (first - due_slot > 1) {
    const std::int64_t middle = due_slot + (first - due_slot) / 2;
    if (due_at(middle, t)) {
      due_slot = middle;
    } else {
      first = middle;
    }
  }
  next_ = first;
}

void FrameSchedule::resume_at(std::int64_t next_index) {
  next_ = std::clamp<std::int64_t>(next_index, 0, max_index);
}

}  // namespace sph::render

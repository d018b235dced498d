#include "render/frame_schedule.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

namespace sph::render {
namespace {

TEST(FrameSchedule, FirstFrameAtT0ThenEveryPeriod) {
  FrameSchedule s(10.0);
  EXPECT_EQ(s.next_index(), 0);
  EXPECT_TRUE(s.due(0.0));
  s.advance();
  EXPECT_FALSE(s.due(0.05));
  EXPECT_TRUE(s.due(0.1));
  EXPECT_DOUBLE_EQ(s.time_of(3), 0.3);
}

// Steps of dt = 0.01 summed 10 times give 0.09999999999999999 < 0.1: the rounding tolerance
// makes frame 1 due at that step rather than one step late.
TEST(FrameSchedule, ToleratesRoundingOfSummedSteps) {
  FrameSchedule s(10.0);
  s.advance();
  double t = 0.0;
  for (int i = 0; i < 10; ++i)
    t += 0.01;
  ASSERT_LT(t, 0.1);
  EXPECT_TRUE(s.due(t));
}

// With the usual loop, a run from 0 to 1 at 30 fps draws frames 0..30 exactly once each.
TEST(FrameSchedule, LoopDrawsEachFrameOnce) {
  FrameSchedule s(30.0, 0.0);
  int frames = 0;
  const double dt = 0.001;
  for (int step = 0; step <= 1000; ++step) {
    const double t = step * dt;
    while (s.due(t)) {
      EXPECT_NEAR(s.time_of(s.next_index()), t, dt);
      ++frames;
      s.advance();
    }
  }
  EXPECT_EQ(frames, 31);
}

TEST(FrameSchedule, OffsetStartAndBadRate) {
  FrameSchedule s(2.0, 1.0);
  EXPECT_FALSE(s.due(0.5));
  EXPECT_TRUE(s.due(1.0));
  EXPECT_THROW(FrameSchedule(0.0), std::invalid_argument);
  EXPECT_THROW(FrameSchedule(-1.0), std::invalid_argument);
  EXPECT_THROW(FrameSchedule(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(FrameSchedule(std::nan("")), std::invalid_argument);
}

/// Where `while (due(t)) advance();` leaves a copy of the schedule: the reference that
/// advance_past must reproduce slot for slot.
std::int64_t looped(FrameSchedule s, double t) {
  while (s.due(t))
    s.advance();
  return s.next_index();
}

// advance_past numbers the frames exactly as the loop over slots does, for the usual rates
// and for steps that skip many slots: every step of randomly sized dt, every fps, the same
// next_index() after each step.
TEST(FrameSchedule, AdvancePastMatchesTheLoopOverSlots) {
  std::mt19937 rng(11);
  for (const double fps : {1.0, 10.0, 24.0, 30.0, 60.0, 1000.0, 1.0 / 3.0}) {
    for (const double t0 : {0.0, 0.25}) {
      FrameSchedule s(fps, t0);
      std::uniform_real_distribution<double> dt(0.0, 3.0 / fps);
      double t = 0.0;
      for (int step = 0; step < 2000; ++step) {
        t += step % 7 == 0 ? 0.01 / fps : dt(rng);
        const std::int64_t expected = looped(s, t);
        s.advance_past(t);
        ASSERT_EQ(s.next_index(), expected) << "fps " << fps << " t " << t;
      }
    }
  }
}

// fps = 1e10 overflowed the int frame counter (stalling at t = 0.21); the index is 64-bit:
// at t = 1, 1e10 + 1 slots have passed (frames 0 .. 1e10), and the next is due at 1 + 1e-10.
TEST(FrameSchedule, ManyFramesPerUnitTimeCountPastTwoToThe31) {
  FrameSchedule s(1e10);
  s.advance_past(0.5);
  EXPECT_EQ(s.next_index(), 5'000'000'001);
  s.advance_past(1.0);
  EXPECT_EQ(s.next_index(), 10'000'000'001);
  EXPECT_FALSE(s.due(1.0));
  EXPECT_TRUE(s.due(1.0 + 1e-10));
  EXPECT_DOUBLE_EQ(s.time_of(s.next_index()), 1.0 + 1e-10);
}

// fps = 1e308 hung at step 1 (1e305 slots passed one by one): advance_past stops at
// max_index in at most 54 tests, after which nothing is due and advance() stays there, so
// neither form of the loop can run on.
TEST(FrameSchedule, AnyFiniteRateStopsAtTheLastSlot) {
  for (const double fps : {1e20, 1e100, 1e308, std::numeric_limits<double>::max()}) {
    FrameSchedule s(fps);
    s.advance_past(1e-3);
    EXPECT_EQ(s.next_index(), FrameSchedule::max_index) << fps;
    EXPECT_FALSE(s.due(1.0));
    s.advance();
    EXPECT_EQ(s.next_index(), FrameSchedule::max_index);
  }
  FrameSchedule infinite_time(30.0);
  infinite_time.advance_past(std::numeric_limits<double>::infinity());
  EXPECT_EQ(infinite_time.next_index(), FrameSchedule::max_index);
  FrameSchedule not_a_time(30.0);
  not_a_time.advance_past(std::nan(""));
  EXPECT_EQ(not_a_time.next_index(), 0);
}

// A resumed run continues from the saved slot in one call, whatever its size; a slot out
// of [0, max_index] (a hostile checkpoint) is clamped.
TEST(FrameSchedule, ResumeAtContinuesFromTheSavedSlot) {
  FrameSchedule s(30.0);
  s.resume_at(90);
  EXPECT_EQ(s.next_index(), 90);
  EXPECT_FALSE(s.due(2.99));
  EXPECT_TRUE(s.due(3.0));
  s.resume_at(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(s.next_index(), FrameSchedule::max_index);
  s.resume_at(-5);
  EXPECT_EQ(s.next_index(), 0);
}

}  // namespace
}  // namespace sph::render

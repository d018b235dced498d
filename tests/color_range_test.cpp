#include "render/color_range.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "render_lattice.hpp"

// The colour range is chosen on the CPU: these tests need no GL context.

namespace sph::render {
namespace {

sph::FluidParams fluid(sph::EquationOfState eos, double rho0, double c, double gamma) {
  sph::FluidParams f;
  f.eos = eos;
  f.rest_density = rho0;
  f.sound_speed = c;
  f.gamma = gamma;
  return f;
}

// A flow at Mach M = U/c compresses the fluid by about M: isothermal (S-15) with c = 10,
// rho0 = 1, U = 1 gives density [0.9, 1.1] and pressure c^2 rho over it, [90, 110], to
// round-off (the arithmetic is rho0 (1 -/+ M), then p of each end).
TEST(PhysicalColorRange, DensityAndPressureFromTheMachNumber) {
  const auto f = fluid(sph::EquationOfState::isothermal, 1.0, 10.0, 1.0);
  const auto density = physical_color_range(Quantity::density, f, 1.0);
  ASSERT_TRUE(density);
  EXPECT_NEAR(density->first, 0.9, 1e-15);
  EXPECT_NEAR(density->second, 1.1, 1e-15);
  const auto pressure = physical_color_range(Quantity::pressure, f, 1.0);
  ASSERT_TRUE(pressure);
  EXPECT_NEAR(pressure->first, 90.0, 1e-12);
  EXPECT_NEAR(pressure->second, 110.0, 1e-12);
}

// The Tait EOS (S-16), rho0 = 1000, c0 = 20, gamma = 7, U = 0.2: M = 0.01, density
// [990, 1010], pressure p0 ((rho/rho0)^7 - 1) with p0 = rho0 c0^2 / 7, negative below rho0.
TEST(PhysicalColorRange, TaitPressureAtTheCompressedEnds) {
  const auto f = fluid(sph::EquationOfState::tait, 1000.0, 20.0, 7.0);
  const auto range = physical_color_range(Quantity::pressure, f, 0.2);
  ASSERT_TRUE(range);
  const double p0 = 1000.0 * 400.0 / 7.0;
  EXPECT_NEAR(range->first, p0 * (std::pow(0.99, 7.0) - 1.0), 1e-9 * p0);
  EXPECT_NEAR(range->second, p0 * (std::pow(1.01, 7.0) - 1.0), 1e-9 * p0);
  EXPECT_LT(range->first, 0.0);
}

// A fluid at rest still gets a range: at least 1e-3 of rho0 either side.
TEST(PhysicalColorRange, AtRestTheHalfWidthIsOneThousandth) {
  const auto f = fluid(sph::EquationOfState::isothermal, 2.0, 10.0, 1.0);
  const auto range = physical_color_range(Quantity::density, f, 0.0);
  ASSERT_TRUE(range);
  EXPECT_DOUBLE_EQ(range->first, 2.0 * (1.0 - 1e-3));
  EXPECT_DOUBLE_EQ(range->second, 2.0 * (1.0 + 1e-3));
}

// Speed (and a custom quantity) have no physical range: the first frame gives it.
TEST(PhysicalColorRange, SpeedHasNone) {
  const auto f = fluid(sph::EquationOfState::isothermal, 1.0, 10.0, 1.0);
  EXPECT_FALSE(physical_color_range(Quantity::speed, f, 1.0));
  EXPECT_FALSE(physical_color_range(Quantity::custom, f, 1.0));
}

// Diverging density maps are centred on rho0, the half width rounded up to two significant
// digits: values in [0.9923, 1.0061] about rho0 = 1 give 1 -/+ 0.0077.
TEST(RoundedColorRange, DivergingDensityIsSymmetricAboutRestDensity) {
  const auto [lo, hi] = rounded_color_range(Quantity::density, true, 1.0, 0.9923, 1.0061);
  EXPECT_NEAR(lo, 1.0 - 0.0077, 1e-15);
  EXPECT_NEAR(hi, 1.0 + 0.0077, 1e-15);
}

// Ends rounded outward to two significant digits of the span: [0.00101, 0.00999] has span
// 0.00898, unit 0.0001: [0.0010, 0.0100]; speed starts at 0 and all-at-rest reads [0, 1].
TEST(RoundedColorRange, EndsRoundOutwardToTwoDigitsOfTheSpan) {
  const auto [lo, hi] = rounded_color_range(Quantity::custom, false, 1.0, 0.00101, 0.00999);
  EXPECT_NEAR(lo, 0.0010, 1e-15);
  EXPECT_NEAR(hi, 0.0100, 1e-15);
  const auto speed = rounded_color_range(Quantity::speed, false, 1.0, 0.0, 0.734);
  EXPECT_EQ(speed.first, 0.0);
  EXPECT_NEAR(speed.second, 0.74, 1e-15);
  EXPECT_EQ(rounded_color_range(Quantity::speed, false, 1.0, 0.0, 0.0), (std::pair{0.0, 1.0}));
}

// Equal values: widened by 1e-3 of their magnitude (at least 1e-12) either side.
TEST(RoundedColorRange, EqualValuesAreWidened) {
  const auto [lo, hi] = rounded_color_range(Quantity::pressure, false, 1.0, 100.0, 100.0);
  EXPECT_DOUBLE_EQ(lo, 99.9);
  EXPECT_DOUBLE_EQ(hi, 100.1);
  const auto zero = rounded_color_range(Quantity::pressure, false, 1.0, 0.0, 0.0);
  EXPECT_EQ(zero, (std::pair{-1e-12, 1e-12}));
}

// Hostile values: spans beyond the doubles, subnormal spans, values at the largest double.
// Whatever rounding does there, the range has finite ends with min < max and holds the
// values (the renderer, the bar and a checkpoint all need one).
TEST(RoundedColorRange, AlwaysFiniteWithMinBelowMax) {
  const double max = std::numeric_limits<double>::max();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::pair<double, double> values[] = {{-max, max},   {0.0, 1e-320}, {1.0, 1.0 + 2e-16},
                                              {max, max},    {-max, -max},  {tiny, tiny},
                                              {1e300, 1e308}};
  for (const Quantity q : {Quantity::density, Quantity::speed, Quantity::pressure}) {
    for (const bool diverging : {false, true}) {
      for (const auto& [lo, hi] : values) {
        SCOPED_TRACE(std::to_string(lo) + " .. " + std::to_string(hi));
        const auto range = rounded_color_range(q, diverging, 1.0, lo, hi);
        EXPECT_TRUE(std::isfinite(range.first) && std::isfinite(range.second));
        EXPECT_LT(range.first, range.second);
        if (q != Quantity::speed && !(q == Quantity::density && diverging)) {
          EXPECT_LE(range.first, lo);
          EXPECT_GE(range.second, hi);
        }
      }
    }
  }
}

// The first frame's range reads the fluid particles only: walls and non-finite values are
// skipped. Custom values 0.06 i on fluid (i < 15), 50 on the wall and a NaN: [0, 0.84].
TEST(FirstFrameColorRange, SkipsWallsAndNonFiniteValues) {
  testing::Lattice l = testing::square_lattice(4, 4);
  std::vector<double> values(l.particles.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    values[i] = 0.06 * static_cast<double>(i);
  l.particles.kind[15] = sph::ParticleKind::wall;
  values[15] = 50.0;
  values[3] = std::numeric_limits<double>::quiet_NaN();
  FrameInput frame;
  frame.particles = &l.particles;
  frame.custom_values = values;
  const auto [lo, hi] = first_frame_color_range(frame, Quantity::custom, false, 1.0);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.84, 1e-12);  // 0.06 x 14
}

}  // namespace
}  // namespace sph::render

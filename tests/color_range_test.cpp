#include "render/color_range.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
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

AutoRangeInput auto_input(Quantity q, double flow_speed = 0.0, double sound_speed = 0.0) {
  AutoRangeInput in;
  in.quantity = q;
  in.flow_speed = flow_speed;
  in.sound_speed = sound_speed;
  return in;
}

std::vector<double> linear_values(double lo, double hi, int n = 1001) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i)
    v.push_back(lo + (hi - lo) * i / (n - 1));
  return v;
}

// A fluid started hydrostatic: density rises linearly with depth, 1000 .. 1010. The 5 %
// margin on the percentiles covers the whole profile, so no particle is saturated at t = 0,
// and the range is no more than 20 % wider than the profile.
TEST(AutoColorRange, HydrostaticProfileIsNotSaturated) {
  AutoRangeInput in = auto_input(Quantity::density);
  in.rest_density = 1000.0;
  const auto [lo, hi] = auto_color_range(linear_values(1000.0, 1010.0), in);
  EXPECT_LE(lo, 1000.0);
  EXPECT_GE(hi, 1010.0);
  EXPECT_LE(hi - lo, 12.0);
}

// A flow started uniform (shear layer: U = 1, c = 10, M = 0.1) shows no density variation at
// t = 0; the range is the predicted one, rho0 (1 +/- M^2) = [0.99, 1.01], not the
// rho0 (1 +/- M) that drowned the flow's ~M^2 variation.
TEST(AutoColorRange, UniformStartGetsTheFlowsMachSquaredVariation) {
  AutoRangeInput in = auto_input(Quantity::density, 1.0, 10.0);
  in.symmetric = true;
  in.centre = 1.0;
  const auto [lo, hi] = auto_color_range(std::vector<double>(100, 1.0), in);
  EXPECT_NEAR(lo, 0.99, 1e-12);
  EXPECT_NEAR(hi, 1.01, 1e-12);
}

// A compressive start (the standing wave u = U sin(2 pi x), M = 0.01) swings the density by
// rho0 M: the floor follows the compressive fraction, and the lattice's fraction is ~1.
TEST(AutoColorRange, AcousticStartGetsRhoZeroM) {
  AutoRangeInput in = auto_input(Quantity::density, 0.01, 1.0);
  in.symmetric = true;
  in.centre = 1.0;
  in.compressive = 1.0;
  const auto [lo, hi] = auto_color_range(std::vector<double>(100, 1.0), in);
  EXPECT_NEAR(lo, 0.99, 1e-12);
  EXPECT_NEAR(hi, 1.01, 1e-12);
  testing::Lattice l = testing::square_lattice(32, 8, 1.0, 0.25);
  for (std::size_t i = 0; i < l.particles.size(); ++i)
    l.particles.vx[i] = 0.01 * std::sin(2.0 * std::numbers::pi * l.particles.x[i]);
  FrameInput frame;
  frame.particles = &l.particles;
  frame.width = l.width;
  frame.height = l.height;
  frame.smoothing_length = l.smoothing_length;
  EXPECT_GT(compressive_fraction(frame), 0.99);
  for (std::size_t i = 0; i < l.particles.size(); ++i) {  // a shear: no divergence
    l.particles.vx[i] = 0.01 * std::sin(2.0 * std::numbers::pi * l.particles.y[i] / 0.25);
  }
  EXPECT_LT(compressive_fraction(frame), 0.01);
}

// Pressure: the dynamic pressure rho0 U^2 / 2 about the median, [100 - 0.5, 100 + 0.5] here.
TEST(AutoColorRange, PressureFloorIsAboutTheMedian) {
  const auto [lo, hi] =
      auto_color_range(std::vector<double>(10, 100.0), auto_input(Quantity::pressure, 1.0, 10.0));
  EXPECT_LE(lo, 99.5);
  EXPECT_GE(hi, 100.5);
  EXPECT_GT(lo, 99.0);
  EXPECT_LT(hi, 101.0);
}

// A sound wave's pressure swings by c^2 rho' = c^2 rho0 M (standing_wave.toml: c = 1,
// rho0 = 1, M = 0.01, p = 1 +/- 0.01), twice Bernoulli's c^2 rho0 M^2 / 2 would not cover it.
TEST(AutoColorRange, AcousticPressureFloorIsCSquaredRhoZeroM) {
  AutoRangeInput in = auto_input(Quantity::pressure, 0.01, 1.0);
  in.rest_density = 1.0;
  in.compressive = 1.0;
  const auto [lo, hi] = auto_color_range(std::vector<double>(100, 1.0), in);
  EXPECT_LE(lo, 0.99);
  EXPECT_GE(hi, 1.01);
  EXPECT_GT(lo, 0.98);  // rounded outward by at most one unit of two significant digits
  EXPECT_LT(hi, 1.02);
}

// Robust: one particle of 1000 far out (a splash) does not stretch the range.
TEST(AutoColorRange, OneOutlierDoesNotStretchTheRange) {
  std::vector<double> values = linear_values(0.0, 1.0, 1000);
  values.push_back(100.0);
  const auto [lo, hi] = auto_color_range(values, auto_input(Quantity::pressure));
  EXPECT_LT(hi, 1.2);
  EXPECT_GT(lo, -0.2);
}

// Speed starts at rest (a dam break) and is given room up to 1.1 U; vorticity is symmetric
// about 0 whatever its values, at least 2 U / box_size either side.
TEST(AutoColorRange, SpeedAndVorticityFloors) {
  const auto speed =
      auto_color_range(std::vector<double>(5, 0.0), auto_input(Quantity::speed, 2.0));
  EXPECT_EQ(speed.first, 0.0);
  EXPECT_GE(speed.second, 2.2);
  EXPECT_LT(speed.second, 2.5);
  const auto omega = auto_color_range(linear_values(-1.0, 3.0), auto_input(Quantity::vorticity));
  EXPECT_DOUBLE_EQ(omega.first, -omega.second);
  EXPECT_GE(omega.second, 3.0);
  AutoRangeInput at_rest = auto_input(Quantity::vorticity, 1.0);
  at_rest.box_size = 0.5;
  const auto still = auto_color_range(std::vector<double>(5, 0.0), at_rest);
  EXPECT_NEAR(still.second, 4.0, 1e-12);  // 2 x 1 / 0.5
}

// { centre = c }: symmetric about the given centre; id and custom use the plain extremes.
TEST(AutoColorRange, SymmetricAboutAGivenCentreAndPlainExtremes) {
  AutoRangeInput in = auto_input(Quantity::custom);
  in.symmetric = true;
  in.centre = 2.0;
  const auto [lo, hi] = auto_color_range({1.5, 2.0, 3.0}, in);
  EXPECT_DOUBLE_EQ(lo + hi, 4.0);
  EXPECT_GE(hi, 3.0);
  const auto dye = auto_color_range({0.0, 0.0, 1.0}, auto_input(Quantity::dye));
  EXPECT_DOUBLE_EQ(dye.first, 0.0);
  EXPECT_DOUBLE_EQ(dye.second, 1.0);
  const auto ids = auto_color_range(linear_values(0.0, 99.0, 100), auto_input(Quantity::id));
  EXPECT_DOUBLE_EQ(ids.first, 0.0);
  EXPECT_DOUBLE_EQ(ids.second, 99.0);
  // No values at all still gives a finite range with min < max.
  const auto none = auto_color_range({}, auto_input(Quantity::density));
  EXPECT_LT(none.first, none.second);
}

// The flow scales: the free-fall speed across the box where gravity acts (dam break: g =
// 9.81, H = 0.25: sqrt(2 g H) = 2.215), the initial speed where it is larger; c(rho0).
TEST(AutoColorRange, FlowScalesFromGravityAndTheInitialSpeed) {
  sph::FluidParams f = fluid(sph::EquationOfState::tait, 1000.0, 14.0, 7.0);
  f.gravity_y = -9.81;
  RenderSettings s;
  set_flow_scales(s, f, sph::Domain{0.5, 0.25, false, false}, 0.0);
  EXPECT_NEAR(s.flow_speed, std::sqrt(2.0 * 9.81 * 0.25), 1e-12);
  EXPECT_NEAR(s.sound_speed, 14.0, 1e-9);
  set_flow_scales(s, f, sph::Domain{0.5, 0.25, false, false}, 5.0);
  EXPECT_DOUBLE_EQ(s.flow_speed, 5.0);
  EXPECT_EQ(si_unit(Quantity::pressure), "Pa");
  EXPECT_EQ(si_unit(Quantity::vorticity), "1/s");
  EXPECT_EQ(si_unit(Quantity::id), "");
}

// ---------------------------------------------------------------------------------------------
// Every range rule on values skewed to each side: a rule that reads one end only shows on
// the other (vorticity from -3 to 1 once got [-2, 2], a quarter of its values saturated).

/// The share of `values` outside [range.first, range.second].
double saturated(const std::vector<double>& values, std::pair<double, double> range) {
  double out = 0.0;
  for (const double v : values)
    out += v < range.first || v > range.second ? 1.0 : 0.0;
  return out / static_cast<double>(values.size());
}

std::vector<double> mirrored(std::vector<double> values, double about = 0.0) {
  for (double& v : values)
    v = 2.0 * about - v;
  return values;
}

// Diverging density about rho0: the half width is the larger excursion, whichever side it
// is on. Skewed high, [0.9990, 1.0123] gives 1 -/+ 0.013; skewed low, 990 .. 1002 about
// 1000 gives 1000 -/+ 10 (not 1000 -/+ 2, which saturated 40 % of a linear profile).
// Tolerance 1e-12: the ends are two-digit roundings, exact to a few ulp.
TEST(RoundedColorRange, DivergingDensityTakesTheLargerExcursionOnEitherSide) {
  const auto high = rounded_color_range(Quantity::density, true, 1.0, 0.9990, 1.0123);
  EXPECT_NEAR(high.first, 1.0 - 0.013, 1e-12);
  EXPECT_NEAR(high.second, 1.0 + 0.013, 1e-12);
  const auto low = rounded_color_range(Quantity::density, true, 1000.0, 990.0, 1002.0);
  EXPECT_NEAR(low.first, 990.0, 1e-9);
  EXPECT_NEAR(low.second, 1010.0, 1e-9);
  EXPECT_EQ(saturated(linear_values(990.0, 1002.0), low), 0.0);
}

// Plain ranges round each end outward on its own side: values mirrored about 0 give the
// mirrored range (to 1e-15 of the span, the roundings' ulp), here [-0.0100, -0.0010].
TEST(RoundedColorRange, PlainRangesMirrorWithTheirValues) {
  const auto up = rounded_color_range(Quantity::custom, false, 1.0, 0.00101, 0.00999);
  const auto down = rounded_color_range(Quantity::custom, false, 1.0, -0.00999, -0.00101);
  EXPECT_NEAR(down.first, -up.second, 1e-15);
  EXPECT_NEAR(down.second, -up.first, 1e-15);
  EXPECT_NEAR(down.first, -0.0100, 1e-15);
}

// A symmetric range (vorticity always; density and custom when asked) reaches the larger
// excursion from its centre on either side: every value between the 1st and 99th percentiles
// (with their 5 % margin: all values of a linear profile) is inside, skewed low as well as
// high, and mirrored values give the mirrored range. Vorticity -3 .. 1: [-3.2, 3.2].
TEST(AutoColorRange, SymmetricRangesHoldTheValuesOnBothSides) {
  const std::vector<double> low = linear_values(-3.0, 1.0);
  const auto omega = auto_color_range(low, auto_input(Quantity::vorticity));
  EXPECT_NEAR(omega.first, -3.2, 1e-12);
  EXPECT_NEAR(omega.second, 3.2, 1e-12);
  EXPECT_EQ(saturated(low, omega), 0.0);
  const auto omega_up = auto_color_range(mirrored(low), auto_input(Quantity::vorticity));
  EXPECT_NEAR(omega_up.first, -omega.second, 1e-12);
  EXPECT_NEAR(omega_up.second, -omega.first, 1e-12);
  // Density about rho0 (a NaN centre: the rest density), 990 .. 1002 and its mirror.
  for (const bool skewed_low : {true, false}) {
    AutoRangeInput in = auto_input(Quantity::density);
    in.symmetric = true;
    in.centre = std::numeric_limits<double>::quiet_NaN();
    in.rest_density = 1000.0;
    const std::vector<double> values =
        skewed_low ? linear_values(990.0, 1002.0) : mirrored(linear_values(990.0, 1002.0), 1000.0);
    const auto range = auto_color_range(values, in);
    EXPECT_NEAR(range.first + range.second, 2000.0, 1e-9) << skewed_low;
    EXPECT_EQ(saturated(values, range), 0.0) << skewed_low;
    EXPECT_LT(range.second - range.first, 1.2 * 2.0 * 10.0) << skewed_low;  // not stretched
  }
  // Custom values about a given centre 2: {1, 2, 2.5} (the plain extremes) and its mirror.
  AutoRangeInput in = auto_input(Quantity::custom);
  in.symmetric = true;
  in.centre = 2.0;
  for (const std::vector<double>& values :
       {std::vector<double>{1.0, 2.0, 2.5}, std::vector<double>{3.0, 2.0, 1.5}}) {
    const auto range = auto_color_range(values, in);
    EXPECT_DOUBLE_EQ(range.first, 1.0);
    EXPECT_DOUBLE_EQ(range.second, 3.0);
  }
}

// The flow's predicted variation widens a plain range on both sides of its centre: a
// uniform density (M = 0.1) gets rho0 (1 -/+ M^2) = [0.99, 1.01]; values all above rho0
// (1 .. 1.05) keep the floor's low end 0.99, values all below (0.95 .. 1) its high end 1.01.
// Tolerance 1e-12: two-digit roundings.
TEST(AutoColorRange, PredictedVariationWidensBothSides) {
  const AutoRangeInput in = auto_input(Quantity::density, 1.0, 10.0);
  const auto uniform = auto_color_range(std::vector<double>(100, 1.0), in);
  EXPECT_NEAR(uniform.first, 0.99, 1e-12);
  EXPECT_NEAR(uniform.second, 1.01, 1e-12);
  const auto above = auto_color_range(linear_values(1.0, 1.05), in);
  EXPECT_NEAR(above.first, 0.99, 1e-12);
  EXPECT_GE(above.second, 1.05);
  const auto below = auto_color_range(linear_values(0.95, 1.0), in);
  EXPECT_NEAR(below.second, 1.01, 1e-12);
  EXPECT_LE(below.first, 0.95);
}

// Robust on both sides: one particle of 1000 far below the others (a splash into a low
// pressure) stretches the range no more than one far above does (OneOutlierDoesNotStretch-
// TheRange); the ends stay within 0.2 of the bulk's [0, 1].
TEST(AutoColorRange, OneLowOutlierDoesNotStretchTheRange) {
  std::vector<double> values = linear_values(0.0, 1.0, 1000);
  values.push_back(-100.0);
  const auto [lo, hi] = auto_color_range(values, auto_input(Quantity::pressure));
  EXPECT_GT(lo, -0.2);
  EXPECT_LT(hi, 1.2);
}

}  // namespace
}  // namespace sph::render

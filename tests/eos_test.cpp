// Equations of state and their internal energy (METHOD.md "Equation of state", "Energy").
#include "sph/eos.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sph {
namespace {

FluidParams fluid(EquationOfState eos, double gamma, double background_pressure = 0.0) {
  FluidParams f;
  f.eos = eos;
  f.gamma = gamma;
  f.background_pressure = background_pressure;
  f.rest_density = 2.0;
  f.sound_speed = 3.0;
  return f;
}

// du/drho = (p - pb) / rho^2 (the first law for a barotropic fluid, with the momentum
// equation's pressure p - pb), checked by central finite differences (step 1e-5 rho0,
// relative tolerance 1e-7), and u(rho0) = 0; pb = 0 and pb = c^2 rho0 / gamma.
TEST(EquationOfState, InternalEnergyDerivativeIsPressureOverDensitySquared) {
  for (const auto& f :
       {fluid(EquationOfState::isothermal, 1.0), fluid(EquationOfState::isothermal, 1.4),
        fluid(EquationOfState::tait, 7.0), fluid(EquationOfState::isothermal, 1.0, 18.0),
        fluid(EquationOfState::tait, 7.0, 5.0)}) {
    const EquationOfStateModel eos(f);
    EXPECT_NEAR(eos.internal_energy(2.0), 0.0, 1e-14);
    for (double rho = 1.8; rho < 2.2; rho += 0.013) {
      const double e = 1e-5 * 2.0;
      const double du = (eos.internal_energy(rho + e) - eos.internal_energy(rho - e)) / (2 * e);
      const double expected = (eos.pressure(rho) - f.background_pressure) / (rho * rho);
      EXPECT_NEAR(du, expected, 1e-7 * std::max(1.0, std::abs(expected))) << rho;
    }
  }
}

// (S-15): p = c^2 rho / gamma, so small waves travel at c / sqrt(gamma).
// (S-16): Tait with p0 = rho0 c0^2 / gamma has p(rho0) = 0 and dp/drho(rho0) = c0^2.
TEST(EquationOfState, PressureAndSoundSpeed) {
  const EquationOfStateModel iso(fluid(EquationOfState::isothermal, 2.0));
  EXPECT_DOUBLE_EQ(iso.pressure(2.0), 9.0 * 2.0 / 2.0);
  EXPECT_DOUBLE_EQ(iso.sound_speed_squared(2.0), 4.5);
  const EquationOfStateModel tait(fluid(EquationOfState::tait, 7.0));
  EXPECT_DOUBLE_EQ(tait.pressure(2.0), 0.0);
  EXPECT_NEAR(tait.sound_speed_squared(2.0), 9.0, 1e-12);
  EXPECT_LT(tait.pressure(1.9), 0.0);  // Tait allows tension below rho0
}

// Tait's (S-16) ratio^gamma is raised by multiplication where gamma is whole (eos.hpp): p,
// dp/drho and u agree with std::pow's formulas to 8 ulp of the magnitudes of their terms
// (the rounding of up to four products and of pow) over rho/rho0 in [0.5, 1.5], for gamma 2,
// 7 and 16; a gamma that is not whole (7.5) and one above 16 (17) take std::pow itself: the
// same bits.
TEST(EquationOfState, WholeGammaByMultiplicationAgreesWithPow) {
  constexpr double kUlps = 8.0 * 2.220446049250313e-16;
  for (const double gamma : {2.0, 7.0, 16.0, 7.5, 17.0}) {
    const FluidParams f = fluid(EquationOfState::tait, gamma);
    const EquationOfStateModel eos(f);
    const double p0 = f.rest_density * f.sound_speed * f.sound_speed / gamma;
    const bool whole = gamma == std::floor(gamma) && gamma <= 16.0;
    for (double ratio = 0.5; ratio <= 1.5; ratio += 0.0137) {
      const double rho = ratio * f.rest_density;
      const double power = std::pow(ratio, gamma), lower = std::pow(ratio, gamma - 1.0);
      const double pressure = p0 * (power - 1.0);
      const double c2 = p0 * gamma * lower / f.rest_density;
      const double scale = p0 / f.rest_density;
      const double u = scale * ((lower - 1.0) / (gamma - 1.0) + 1.0 / ratio - 1.0);
      if (whole) {
        EXPECT_NEAR(eos.pressure(rho), pressure, kUlps * p0 * (power + 1.0)) << gamma << ratio;
        EXPECT_NEAR(eos.sound_speed_squared(rho), c2, kUlps * c2) << gamma << " " << ratio;
        const double terms = scale * ((lower + 1.0) / (gamma - 1.0) + 1.0 / ratio + 1.0);
        EXPECT_NEAR(eos.internal_energy(rho), u, kUlps * terms) << gamma << " " << ratio;
      } else {
        EXPECT_EQ(eos.pressure(rho), pressure) << gamma << " " << ratio;
        EXPECT_EQ(eos.sound_speed_squared(rho), c2);
        EXPECT_EQ(eos.internal_energy(rho), u);
      }
    }
  }
}

}  // namespace
}  // namespace sph

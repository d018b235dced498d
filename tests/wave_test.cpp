// A standing sound wave oscillates with the period set by the EOS's sound speed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core_fixtures.hpp"

namespace sph {
namespace {

// u = U sin(2 pi x) in a periodic box 1 x 0.2 (L = 1), U = 0.01 c (Mach 0.01, linear).
// The mode amplitude A(t) = sum m vx sin(2 pi x) goes as cos(2 pi t / T) with
// T = L / sqrt(dp/drho). We locate its zero crossings by linear interpolation and take
// T = 2 (t2 - t1). 100 particles per wavelength; tolerances per case (below).
double measured_period(EquationOfState eos, double gamma, double sound_speed, DensityMethod method,
                       Lattice lattice, double h_over_dx, double background_pressure) {
  testing::State s = testing::lattice_state(
      1.0, 0.2, 0.01,
      [](double x, double) {
        return std::array<double, 2>{0.01 * std::sin(2 * testing::kPi * x), 0.0};
      },
      0.0, lattice, h_over_dx);
  s.params.fluid.eos = eos;
  s.params.fluid.gamma = gamma;
  s.params.fluid.sound_speed = sound_speed;
  s.params.fluid.density = method;
  s.params.fluid.background_pressure = background_pressure;
  s.params.time.t_end = 5.0;
  Simulation sim(s.params, s.particles);
  auto amplitude = [&] {
    const Particles& p = sim.particles();
    double a = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      a += p.mass[i] * p.vx[i] * std::sin(2 * testing::kPi * p.x[i]);
    }
    return a;
  };
  std::vector<double> crossings;
  double previous = amplitude(), previous_time = 0.0;
  while (crossings.size() < 3 && sim.time() < s.params.time.t_end) {
    if (sim.step() != StepStatus::ok) {  // one failure, not one per remaining step
      ADD_FAILURE() << "diverged: " << sim.divergence_reason();
      return 0.0;
    }
    const double now = amplitude();
    if ((previous > 0) != (now > 0)) {
      crossings.push_back(previous_time +
                          (sim.time() - previous_time) * previous / (previous - now));
    }
    previous = now;
    previous_time = sim.time();
  }
  EXPECT_EQ(crossings.size(), 3u);
  if (crossings.size() < 3) return 0.0;
  return crossings[2] - crossings[0];
}

// (S-15) has a background pressure c^2 rho0 / gamma, and the symmetric pressure term turns
// it into a lattice stiffness that shifts the wave speed by an amount set by h/dx, not by
// resolution (square lattice: period -8% at h/dx = 1.2, -6% at 1.3, -0.05% at 2.0; hex:
// -8% at 1.0, +6% at 1.3). The test uses the square lattice at h/dx = 2.0, as
// standing_wave.toml does. Tait (S-16) has no background pressure and is accurate on the
// square lattice at h/dx = 1.2.
TEST(StandingWave, PeriodMatchesTheEquationOfStateSoundSpeed) {
  struct Case {
    EquationOfState eos;
    double gamma, c;
    double expected_period;  // L / sqrt(dp/drho)
    Lattice lattice;
    double h_over_dx;
    double background_pressure;
    double tolerance;  // on period / expected - 1, 2-4 times the larger measured error
  };
  for (const DensityMethod method : {DensityMethod::summation, DensityMethod::continuity}) {
    for (const Case c :
         {// measured (summation, continuity): -5.3e-4, -1.6e-4
          Case{EquationOfState::isothermal, 1.0, 1.0, 1.0, Lattice::square, 2.0, 0.0, 2e-3},
          // (S-15) with gamma = 2: waves travel at c / sqrt(2), not c. -9.2e-4, -7.3e-4
          Case{EquationOfState::isothermal, 2.0, 1.0, std::sqrt(2.0), Lattice::square, 2.0, 0.0,
               3e-3},
          // (S-16): dp/drho = c0^2 at rho0. +9.9e-3, +9.8e-3
          Case{EquationOfState::tait, 7.0, 2.0, 0.5, Lattice::square, 1.2, 0.0, 2e-2},
          // (S-15) with its background pressure c^2 rho0 subtracted in the momentum
          // equation (fluid.background_pressure): accurate at h/dx = 1.3 and 1.5 too.
          // -9.4e-3, -9.6e-3; +1.6e-2, +1.6e-2
          Case{EquationOfState::isothermal, 1.0, 1.0, 1.0, Lattice::square, 1.3, 1.0, 2e-2},
          Case{EquationOfState::isothermal, 1.0, 1.0, 1.0, Lattice::hex, 1.5, 1.0, 3e-2}}) {
      const double period = measured_period(c.eos, c.gamma, c.c, method, c.lattice, c.h_over_dx,
                                            c.background_pressure);
      EXPECT_NEAR(period / c.expected_period, 1.0, c.tolerance)
          << to_string(c.eos) << " gamma " << c.gamma << " " << to_string(method) << " h/dx "
          << c.h_over_dx << " pb " << c.background_pressure;
    }
  }
}

}  // namespace
}  // namespace sph

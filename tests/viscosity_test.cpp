// The laminar viscosity (Morris, Fox & Zhu 1997; config.hpp ViscosityParams) against the
// viscous Taylor-Green vortex, an exact solution of the Navier-Stokes equations: in the
// periodic unit box u = -cos(2 pi x) sin(2 pi y) e^(-8 pi^2 nu t) (v likewise), so the
// kinetic energy decays as e^(-16 pi^2 nu t). The pair terms themselves are checked by hand
// in oracle_test, their conservation in conservation_test, every copy's bits in
// pair_sweeps_test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core_fixtures.hpp"

namespace sph {
namespace {

using testing::kPi;

/// The method taylor_green_viscous.toml had until 2026-12-23, at spacing 1/n: hex lattice
/// with jitter 0.05, Wendland C2 at h/dx = 2, summation density, (S-15) at c = 10 with
/// pb = c^2 rho0, shifting A = 3, leapfrog at cfl 0.25, nu = 0.01 (Re = 100) with the guard
/// 0.001 h^2. (The scene now integrates its density from the exact pressure at h/dx 2.5:
/// docs/validation/viscous_taylor_green.md; the laminar term's rate holds in both.)
testing::State viscous_taylor_green(int n, double nu, double t_end) {
  testing::State s = testing::lattice_state(1.0, 1.0, 1.0 / n, testing::taylor_green, 0.05,
                                            Lattice::hex, 2.0, KernelKind::wendland_c2);
  s.params.fluid.sound_speed = 10.0;
  s.params.fluid.background_pressure = 100.0;
  s.params.fluid.viscosity.kinematic = nu;
  s.params.fluid.viscosity.laminar_eta2 = 0.001;
  s.params.shifting.coefficient = 3.0;
  s.params.time.t_end = t_end;
  return s;
}

struct Decay {
  double rate;  ///< least-squares slope of -ln KE(t) over every step [1/time]
  double l1;    ///< mean | |v| - |v_exact| | / mean |v_exact| at t_end
};

Decay decay_of(const testing::State& s, double nu) {
  Simulation sim(s.params, s.particles);
  std::vector<double> t{0.0}, log_ke{std::log(sim.diagnostics().kinetic_energy)};
  while (sim.time() < s.params.time.t_end * (1.0 - 1e-12)) {
    EXPECT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
    t.push_back(sim.time());
    log_ke.push_back(std::log(sim.diagnostics().kinetic_energy));
  }
  const double count = static_cast<double>(t.size());
  double st = 0.0, sl = 0.0, stt = 0.0, stl = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k];
    sl += log_ke[k];
    stt += t[k] * t[k];
    stl += t[k] * log_ke[k];
  }
  const double slope = (count * stl - st * sl) / (count * stt - st * st);
  const Particles& p = sim.particles();
  const double fade = std::exp(-8.0 * kPi * kPi * nu * sim.time());
  double error = 0.0, exact_sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto [u, v] = testing::taylor_green(p.x[i], p.y[i]);
    const double exact = fade * std::hypot(u, v);
    error += std::abs(std::hypot(p.vx[i], p.vy[i]) - exact);
    exact_sum += exact;
  }
  return {-slope, error / exact_sum};
}

// 40^2 particles (hex, 40 x 46) to t = 0.5 (1000 steps), at nu = 0.01 (Re = 100) and 0.02
// (Re = 50): the decay rate of KE within 1 % of 16 pi^2 nu (issue 12's goal for the scene;
// measured -0.41 % and -0.74 %), and the L1 speed error at t = 0.5 below 0.04 (measured
// 0.018 and 0.019). Without the term (nu = 0) the rate is the method's own dissipation
// (shifting), below 1 % of the viscous one at nu = 0.01 (measured 0.36 %): the decay is the
// laminar term's.
TEST(LaminarViscosity, TaylorGreenKineticEnergyDecaysAtSixteenPiSquaredNu) {
  for (const double nu : {0.01, 0.02}) {
    const double expected = 16.0 * kPi * kPi * nu;
    const Decay d = decay_of(viscous_taylor_green(40, nu, 0.5), nu);
    EXPECT_NEAR(d.rate / expected, 1.0, 0.01) << "nu " << nu;
    EXPECT_LT(d.l1, 0.04) << "nu " << nu;
  }
  const Decay inviscid = decay_of(viscous_taylor_green(40, 0.0, 0.5), 0.0);
  EXPECT_LT(std::abs(inviscid.rate), 0.01 * 16.0 * kPi * kPi * 0.01);
}

// The explicit viscous step is stable for dt <= 0.125 h^2 / nu (Morris et al. 1997): where
// that is below the Courant step cfl h / c (nu = 1, h = 0.05: 3.1e-4 against 1.25e-3), the
// fixed step is the viscous bound (to rounding); at nu = 0.01 it is the Courant step.
TEST(LaminarViscosity, TimeStepKeepsTheViscousBound) {
  for (const double nu : {1.0, 0.01}) {
    testing::State s = viscous_taylor_green(20, nu, 1.0);
    s.params.shifting.coefficient = 0.0;
    Simulation sim(s.params, s.particles);
    ASSERT_EQ(sim.step(), StepStatus::ok);
    const double h = s.params.smoothing_length;
    const double expected = std::min(0.25 * h / 10.0, 0.125 * h * h / nu);
    EXPECT_NEAR(sim.time(), expected, 1e-12 * expected) << "nu " << nu;
  }
}

}  // namespace
}  // namespace sph

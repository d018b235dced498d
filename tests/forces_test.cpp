// Pressure and viscosity forces: directions, balance and rest states.
#include "sph/forces.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core_fixtures.hpp"
#include "sph/neighbor_grid.hpp"

namespace sph {
namespace {

// METHOD.md "Sign": two particles closer than the rest spacing are pushed apart.
// First an isolated pair (isothermal, so the pressure is positive) at several separations
// inside the support: each is accelerated away from the other along the joining line.
TEST(Forces, IsolatedPairRepels) {
  for (const double separation : {0.01, 0.03, 0.06, 0.1}) {
    SimulationParams params;
    params.smoothing_length = 0.065;
    Particles p;
    p.resize(2);
    p.x = {0.5, 0.5 + separation * 0.8};
    p.y = {0.5, 0.5 + separation * 0.6};
    p.mass = {0.0025, 0.0025};
    p.id = {0, 1};
    Simulation sim(params, p);
    const Particles& q = sim.particles();
    const std::size_t a = q.id[0] == 0 ? 0 : 1, b = 1 - a;
    const double rx = q.x[b] - q.x[a], ry = q.y[b] - q.y[a];
    EXPECT_LT(q.ax[a] * rx + q.ay[a] * ry, 0.0) << separation;  // a moves away from b
    EXPECT_GT(q.ax[b] * rx + q.ay[b] * ry, 0.0) << separation;  // b moves away from a
    EXPECT_NEAR(q.ax[a] * ry - q.ay[a] * rx, 0.0, 1e-9 * std::hypot(q.ax[a], q.ay[a]));
  }
}

// Then inside a lattice at rest, for both equations of state: particle a moves 20% of the
// spacing towards its right neighbour b. The pair is compressed and its separation is
// accelerated outwards (a_b - a_a along the joining line > 0), and a, which moved, is
// pushed back. (With Tait, b alone may be pulled left by neighbours a left behind under
// tension, so the pair's relative acceleration is what the test asserts.)
TEST(Forces, CompressedPairInALatticeIsPushedApart) {
  for (const EquationOfState eos : {EquationOfState::isothermal, EquationOfState::tait}) {
    testing::State s = testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest);
    s.params.fluid.eos = eos;
    s.params.fluid.gamma = eos == EquationOfState::tait ? 7.0 : 1.0;
    // Particle a at (0.525, 0.525) and b, its right neighbour at (0.575, 0.525).
    std::size_t a = 0, b = 0;
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      if (std::abs(s.particles.x[i] - 0.525) < 1e-9 && std::abs(s.particles.y[i] - 0.525) < 1e-9)
        a = i;
      if (std::abs(s.particles.x[i] - 0.575) < 1e-9 && std::abs(s.particles.y[i] - 0.525) < 1e-9)
        b = i;
    }
    ASSERT_NE(a, b);
    const std::uint32_t id_a = s.particles.id[a], id_b = s.particles.id[b];
    s.particles.x[a] += 0.01;
    Simulation sim(s.params, s.particles);
    const Particles& p = sim.particles();
    std::size_t ia = 0, ib = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.id[i] == id_a) ia = i;
      if (p.id[i] == id_b) ib = i;
    }
    EXPECT_LT(p.ax[ia], 0.0) << to_string(eos);             // a is pushed left, away from b
    EXPECT_GT(p.ax[ib] - p.ax[ia], 0.0) << to_string(eos);  // the pair separates
    EXPECT_GT(p.density[ia], s.params.fluid.rest_density);  // the pair is compressed
    EXPECT_NEAR(p.ay[ia], 0.0, 1e-9 * std::abs(p.ax[ia]));  // along the joining line
  }
}

// The sweeps (pair-once, SIMD blocks, skipped blocks, equal-mass shortcut) compute exactly
// the sums of (S-11) and of the momentum equation with Pi_ij (S-20) and of (S-3): compared
// with a direct O(N^2) sum over minimum images with kernel.hpp's piecewise kernel, to 1e-12
// of each sum's scale, for equal masses and for masses that differ by up to 30%.
TEST(Forces, SweepsEqualADirectSumWithEqualAndUnequalMasses) {
  for (const bool equal : {true, false}) {
    for (const DensityMethod method : {DensityMethod::summation, DensityMethod::continuity}) {
      testing::State s =
          testing::lattice_state(1.0, 0.8, 0.05, testing::several_modes, 0.2, Lattice::hex, 1.4);
      Particles& p = s.particles;
      const std::size_t n = p.size();
      for (std::size_t i = 0; i < n; ++i) {
        if (!equal) p.mass[i] *= 1.0 + 0.3 * std::sin(7.0 * static_cast<double>(i));
        p.density[i] = 1.0 + 0.01 * std::cos(3.0 * static_cast<double>(i));  // continuity
      }
      const double h = s.params.smoothing_length;
      ViscosityParams viscosity;
      viscosity.alpha = 0.5;
      viscosity.beta = 1.0;
      FluidParams fluid = s.params.fluid;
      fluid.density = method;
      const ForceModel model{s.params.domain,
                             CubicSpline(h),
                             EquationOfStateModel(fluid),
                             viscosity,
                             fluid.sound_speed,
                             method,
                             2};
      NeighborGrid grid(s.params.domain, 2.0 * h);
      testing::sort_by_cell(p, grid);
      const Particles before = p;  // cell order, the sweeps' input
      ForceEvaluator evaluator(model);
      const double heating = evaluator.evaluate(p, grid);

      const CubicSpline kernel(h);
      const EquationOfStateModel eos(fluid);
      const Domain& d = s.params.domain;
      std::vector<double> rho(n), ax(n, 0.0), ay(n, 0.0), rate(n, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        rho[i] = before.density[i];
        if (method == DensityMethod::continuity) continue;
        rho[i] = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
          const double dx = std::remainder(before.x[i] - before.x[j], d.width);
          const double dy = std::remainder(before.y[i] - before.y[j], d.height);
          rho[i] += before.mass[j] * kernel.value(std::hypot(dx, dy));  // (S-11)
        }
      }
      double heat = 0.0, a_scale = 0.0, rate_scale = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double pi = (eos.pressure(rho[i]) - eos.background_pressure()) / (rho[i] * rho[i]);
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i) continue;
          const double dx = std::remainder(before.x[i] - before.x[j], d.width);
          const double dy = std::remainder(before.y[i] - before.y[j], d.height);
          const double r = std::hypot(dx, dy);
          if (r >= 2.0 * h) continue;
          const double f = kernel.gradient_factor(r);
          const double pj = (eos.pressure(rho[j]) - eos.background_pressure()) / (rho[j] * rho[j]);
          const double dvx = before.vx[i] - before.vx[j], dvy = before.vy[i] - before.vy[j];
          const double v_dot_r = dvx * dx + dvy * dy;
          double viscous = 0.0;  // (S-20, S-21)
          if (v_dot_r < 0.0) {
            const double mu = h * v_dot_r / (r * r + viscosity.eta2 * h * h);
            viscous = (-viscosity.alpha * fluid.sound_speed * mu + viscosity.beta * mu * mu) /
                      (0.5 * (rho[i] + rho[j]));
          }
          const double term = before.mass[j] * (pi + pj + viscous) * f;
          ax[i] -= term * dx;
          ay[i] -= term * dy;
          a_scale = std::max(a_scale, std::abs(term) * r);
          rate[i] += before.mass[j] * f * v_dot_r;  // (S-3)
          rate_scale = std::max(rate_scale, std::abs(before.mass[j] * f * v_dot_r));
          heat += 0.5 * before.mass[i] * before.mass[j] * viscous * f * v_dot_r;
        }
      }
      const std::string what = std::string(equal ? "equal" : "unequal") + " masses, " +
                               (method == DensityMethod::summation ? "summation" : "continuity");
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_NEAR(p.density[i], rho[i], 1e-12 * rho[i]) << what << ", particle " << i;
        EXPECT_NEAR(p.ax[i], ax[i], 1e-12 * a_scale) << what << ", particle " << i;
        EXPECT_NEAR(p.ay[i], ay[i], 1e-12 * a_scale) << what << ", particle " << i;
        if (method == DensityMethod::continuity) {
          EXPECT_NEAR(p.density_rate[i], rate[i], 1e-12 * rate_scale) << what << ", " << i;
        }
      }
      EXPECT_NEAR(heating, heat, 1e-12 * std::abs(heat) + 1e-300) << what;
      EXPECT_GT(heat, 0.0) << what;  // the flow compresses somewhere: Pi_ij heats
    }
  }
}

// A periodic lattice at rest is an equilibrium (every site is a centre of symmetry):
// velocities stay at round-off level (< 1e-12 with c = 10) and density stays rho0 (1e-12
// relative), for both density methods. Leapfrog and predictor-corrector are stable for
// the lattice's sound modes at cfl 0.25 and hold this over 400 steps; the two Euler
// schemes amplify every oscillation by a factor > 1 per step (docs/VALIDATION.md charts it), so
// round-off grows and they are held to it over 20 steps only. h/dx = 1.2: at h/dx = 1.3 the
// square lattice is itself unstable under the isothermal background pressure.
TEST(Forces, LatticeAtRestStaysAtRest) {
  for (const Integrator integrator : {Integrator::euler, Integrator::modified_euler,
                                      Integrator::predictor_corrector, Integrator::leapfrog}) {
    const bool stable =
        integrator == Integrator::predictor_corrector || integrator == Integrator::leapfrog;
    for (const DensityMethod method : {DensityMethod::summation, DensityMethod::continuity}) {
      testing::State s = testing::lattice_state(1.0, 0.5, 0.05, testing::at_rest);
      s.params.time.integrator = integrator;
      s.params.fluid.density = method;
      Simulation sim(s.params, s.particles);
      for (int k = 0; k < (stable ? 400 : 20); ++k)
        ASSERT_EQ(sim.step(), StepStatus::ok);
      const Diagnostics d = sim.diagnostics();
      EXPECT_LT(d.max_speed, 1e-12) << to_string(integrator) << " " << to_string(method);
      EXPECT_NEAR(d.density_min, 1.0, 1e-12);
      EXPECT_NEAR(d.density_max, 1.0, 1e-12);
    }
  }
}

// The lattice instability is the background pressure's: at h/dx = 1.3 the square lattice
// at rest under (S-15) (pb = c^2 rho0 = 100 acting) amplifies round-off to > 1e-6 within
// 1000 leapfrog steps, and with fluid.background_pressure = c^2 rho0 / gamma it stays at
// round-off (< 1e-12) over the same run.
TEST(Forces, BackgroundPressureMakesTheSquareLatticeUnstable) {
  for (const bool subtract : {false, true}) {
    testing::State s =
        testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest, 0.0, Lattice::square, 1.3);
    if (subtract) s.params.fluid.background_pressure = 100.0;
    Simulation sim(s.params, s.particles);
    for (int k = 0; k < 1000; ++k)
      ASSERT_EQ(sim.step(), StepStatus::ok);
    if (subtract) {
      EXPECT_LT(sim.diagnostics().max_speed, 1e-12);
    } else {
      EXPECT_GT(sim.diagnostics().max_speed, 1e-6);
    }
  }
}

// Artificial viscosity only heats (dE_visc/dt >= 0, METHOD.md "Energy"), and it is
// Galilean invariant: a uniformly translating lattice (v_ij = 0 for every pair) is not
// heated at all.
TEST(Forces, ViscosityHeatsACompressingFlowButNotATranslation) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.05, [](double x, double) {
    return std::array<double, 2>{0.1 * std::sin(2 * testing::kPi * x), 0.0};
  });
  s.params.fluid.viscosity.alpha = 1.0;
  s.params.fluid.viscosity.beta = 2.0;
  Simulation compressing(s.params, s.particles);
  ASSERT_EQ(compressing.step(), StepStatus::ok);
  EXPECT_GT(compressing.dissipated_energy(), 0.0);

  testing::State t = testing::lattice_state(1.0, 1.0, 0.05, [](double, double) {
    return std::array<double, 2>{0.3, -0.2};
  });
  t.params.fluid.viscosity.alpha = 1.0;
  t.params.fluid.viscosity.beta = 2.0;
  Simulation translating(t.params, t.particles);
  for (int k = 0; k < 10; ++k)
    ASSERT_EQ(translating.step(), StepStatus::ok);
  // Round-off makes v_ij ~ 1e-17 after a few steps: heating ~1e-28, against KE ~ 0.07.
  EXPECT_LT(translating.dissipated_energy(), 1e-20);
}

}  // namespace
}  // namespace sph

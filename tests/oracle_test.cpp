// Physical facts of the core checked against answers worked out here, not by the code under
// test: an exact translation in a non-square periodic box, each integrator's closed-form
// amplification factor on a linear sound mode, and the pair terms of the momentum equation
// (pressure, EOS, artificial and laminar viscosity, wall force) computed by hand for two
// particles.
// scripts/mutation-check.sh lists the small bugs these tests are meant to catch.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core_fixtures.hpp"
#include "sph/walls.hpp"

namespace sph {
namespace {

using testing::kPi;

// ---------------------------------------------------------------------------------------
// Uniform translation of a lattice in a non-square periodic box.

// A uniform velocity (0.6, 0.8) (speed 1) carries the lattice of a 1 x 0.5 periodic box
// across both edges: every particle crosses the y edge (0.56 box heights by t = 0.35) and
// part of them the x edge. Pair separations never change, so the summation density
// stays rho0 and the speed stays 1 at every step, and every particle moves by (0.6, 0.8) t
// modulo the box. Only round-off disturbs the lattice, and the integrators amplify it as
// they amplify sound modes: tolerances per integrator at about 5 times the measured
// deviation (in the comments). A y wrap by the box width instead of its height gives
// density errors of 0.09 and speeds up to 6.
TEST(Oracle, TranslationAcrossBothEdgesOfANonSquareBoxKeepsRestDensityAndSpeed) {
  struct Case {
    Integrator integrator;
    double density, speed;  // tolerances on |rho - rho0| and ||v| - 1|
  };
  for (const Case c : {Case{Integrator::euler, 3e-9, 2e-8},             // measured 5.8e-10, 4.1e-9
                       Case{Integrator::modified_euler, 1e-11, 6e-11},  // 1.8e-12, 1.2e-11
                       Case{Integrator::predictor_corrector, 2e-13, 1.3e-12},  // 4e-14, 2.6e-13
                       Case{Integrator::leapfrog, 5e-14, 3.5e-13}}) {          // 9e-15, 7e-14
    testing::State s = testing::lattice_state(1.0, 0.5, 1.0 / 32, [](double, double) {
      return std::array<double, 2>{0.6, 0.8};
    });
    // Tait (S-16): no background pressure, whose lattice instability (forces_test) would
    // grow from round-off under explicit Euler.
    s.params.fluid.eos = EquationOfState::tait;
    s.params.fluid.gamma = 7.0;
    s.params.time.integrator = c.integrator;
    s.params.time.t_end = 0.35;
    Simulation sim(s.params, s.particles);
    double worst_density = 0.0, worst_speed = 0.0, min_y = 1.0, max_y = 0.0;
    while (sim.time() < s.params.time.t_end * (1.0 - 1e-12)) {
      ASSERT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
      const Particles& p = sim.particles();
      for (std::size_t i = 0; i < p.size(); ++i) {
        worst_density = std::max(worst_density, std::abs(p.density[i] - 1.0));
        worst_speed = std::max(worst_speed, std::abs(std::hypot(p.vx[i], p.vy[i]) - 1.0));
        min_y = std::min(min_y, p.y[i]);
        max_y = std::max(max_y, p.y[i]);
      }
    }
    const std::string label(to_string(c.integrator));
    EXPECT_LT(worst_density, c.density) << label;
    EXPECT_LT(worst_speed, c.speed) << label;
    EXPECT_GE(min_y, 0.0) << label;
    EXPECT_LT(max_y, 0.5) << label;
    // Every particle moved by (0.6, 0.8) t, modulo the box (measured: 1.5e-11 for Euler).
    const Particles& p = sim.particles();
    double worst_position = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double x0 = s.particles.x[p.id[i]], y0 = s.particles.y[p.id[i]];
      worst_position =
          std::max({worst_position, std::abs(std::remainder(p.x[i] - x0 - 0.6 * sim.time(), 1.0)),
                    std::abs(std::remainder(p.y[i] - y0 - 0.8 * sim.time(), 0.5))});
    }
    EXPECT_LT(worst_position, 1e-10) << label;
  }
}

// ---------------------------------------------------------------------------------------
// Each integrator's update on a linear sound mode.
//
// A small displacement u_i = U sin(k X_i) of a periodic square lattice (X_i the sites)
// along one axis, with velocity V sin(k X_i), is one normal mode of the linearised SPH
// equations (the lattice's translation and mirror symmetry): a harmonic oscillator
// u'' = -w^2 u. w^2 is read once from the acceleration of a displaced lattice at rest, so
// the oracle below does not depend on any integrator. With a = -w^2 u and z = w dt, one
// step maps (u, v) by the matrix M:
//   Euler (S-23a,b):           u+ = u + dt v,                  v+ = v + dt a
//   modified Euler (S-23c,d):  u+ = u + dt v + dt^2/2 a,       v+ = v + dt a
//   predictor-corrector (S-24): with the midpoint a_m = -w^2 (u + dt/2 v),
//                              u+ = u + dt v + dt^2/2 a_m,     v+ = v + dt a_m
//   leapfrog (kick-drift-kick): u+ = u + dt v + dt^2/2 a,      v+ = v + dt/2 (a + a+)
// (symplectic Euler, u+ = u + dt v+, differs from modified Euler by dt^2/2 a in u+).

struct Mode {
  double u, v;  // amplitudes of displacement and velocity
};

Mode exact_step(Integrator integrator, Mode m, double w2, double dt) {
  const double a = -w2 * m.u;
  switch (integrator) {
    case Integrator::euler:
      return {m.u + dt * m.v, m.v + dt * a};
    case Integrator::modified_euler:
      return {m.u + dt * m.v + 0.5 * dt * dt * a, m.v + dt * a};
    case Integrator::predictor_corrector: {
      const double a_mid = -w2 * (m.u + 0.5 * dt * m.v);
      return {m.u + dt * m.v + 0.5 * dt * dt * a_mid, m.v + dt * a_mid};
    }
    case Integrator::leapfrog: {
      const double u_new = m.u + dt * m.v + 0.5 * dt * dt * a;
      return {u_new, m.v + 0.5 * dt * (a - w2 * u_new)};
    }
  }
  return m;
}

/// The periodic lattice of the mode: 32 sites per unit length along `axis` (0: x, 1: y),
/// 8 across, Tait (S-16) with gamma 7 and c0 10 (no background pressure), h/dx 1.2.
testing::State mode_lattice(int axis) {
  testing::State s = testing::lattice_state(axis == 0 ? 1.0 : 0.25, axis == 0 ? 0.25 : 1.0,
                                            1.0 / 32, testing::at_rest);
  s.params.fluid.eos = EquationOfState::tait;
  s.params.fluid.gamma = 7.0;
  s.params.fluid.sound_speed = 10.0;
  return s;
}

double site_of(const testing::State& s, std::size_t id, int axis) {
  return axis == 0 ? s.particles.x[id] : s.particles.y[id];
}

/// Projections of the displacement and the velocity along `axis` on sin(k X).
Mode project(const testing::State& s, const Particles& p, int axis, double k) {
  double u = 0.0, v = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double site = site_of(s, p.id[i], axis);
    const double shape = std::sin(k * site);
    const double position = axis == 0 ? p.x[i] : p.y[i];
    u += std::remainder(position - site, 1.0) * shape;
    v += (axis == 0 ? p.vx[i] : p.vy[i]) * shape;
    norm += shape * shape;
  }
  return {u / norm, v / norm};
}

/// The lattice with the mode (U, V) laid on it.
Particles with_mode(const testing::State& s, int axis, double k, Mode m) {
  Particles p = s.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double shape = std::sin(k * site_of(s, i, axis));
    double& position = axis == 0 ? p.x[i] : p.y[i];
    position += m.u * shape;
    (axis == 0 ? p.vx[i] : p.vy[i]) = m.v * shape;
  }
  return p;
}

// 40 steps at cfl 0.5 of the mode k = 4 pi (two wavelengths in the box), from U = 1e-7
// (3e-6 dx) and V = 0.5 w U, along x and along y; the state after every step against
// M^n (U, V), in units of the amplitude sqrt(U^2 + (V/w)^2). Measured (the nonlinear and
// round-off remainder; it is 100 times larger at U = 1e-6): at most 6e-10 for every
// integrator and axis; tolerance 3e-9. The bugs it is there for differ by far more:
// symplectic Euler for modified Euler, or a leapfrog half step of 0.505 dt, by more than 1e-3.
TEST(Oracle, EachIntegratorAdvancesALinearSoundModeByItsAmplificationMatrix) {
  const double k = 4.0 * kPi;
  for (const int axis : {0, 1}) {
    testing::State s = mode_lattice(axis);
    s.params.time.cfl = 0.5;
    const double dt = s.params.time.cfl * s.params.smoothing_length / s.params.fluid.sound_speed;
    // w^2 from the acceleration of the displaced lattice at rest.
    const double amplitude = 1e-7;
    const Simulation displaced(s.params, with_mode(s, axis, k, {amplitude, 0.0}));
    double w2 = 0.0;
    {
      const Particles& p = displaced.particles();
      double sum = 0.0, norm = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double shape = std::sin(k * site_of(s, p.id[i], axis));
        sum += (axis == 0 ? p.ax[i] : p.ay[i]) * shape;
        norm += shape * shape;
      }
      w2 = -sum / (norm * amplitude);
    }
    // The continuum's w = c k, less the kernel's smoothing (about 5% at 16 dx per wavelength).
    ASSERT_NEAR(std::sqrt(w2) / (10.0 * k), 0.95, 0.05) << "axis " << axis;
    for (const Integrator integrator : {Integrator::euler, Integrator::modified_euler,
                                        Integrator::predictor_corrector, Integrator::leapfrog}) {
      s.params.time.integrator = integrator;
      const Mode start{amplitude, 0.5 * std::sqrt(w2) * amplitude};
      Simulation sim(s.params, with_mode(s, axis, k, start));
      Mode expected = start;
      double worst = 0.0;
      for (int n = 0; n < 40; ++n) {
        ASSERT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
        expected = exact_step(integrator, expected, w2, dt);
        const Mode got = project(s, sim.particles(), axis, k);
        const double scale = std::hypot(expected.u, expected.v / std::sqrt(w2));
        worst = std::max(
            worst, std::hypot(got.u - expected.u, (got.v - expected.v) / std::sqrt(w2)) / scale);
      }
      EXPECT_LT(worst, 3e-9) << to_string(integrator) << " axis " << axis;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Two particles: the pair terms by hand.

// Monaghan's cubic spline (METHOD.md "Kernel"), written out here: W = sigma/h^2 f(q),
// grad_i W_ij = sigma/h^3 f'(q) (r_i - r_j)/r, sigma = 10/(7 pi).
double spline_f(double q) {
  if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
  if (q < 2.0) return 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
  return 0.0;
}
double spline_df(double q) {
  if (q < 1.0) return -3.0 * q + 2.25 * q * q;
  if (q < 2.0) return -0.75 * (2.0 - q) * (2.0 - q);
  return 0.0;
}
const double kSigma = 10.0 / (7.0 * kPi);

struct Pair {
  double x[2], y[2], vx[2], vy[2], m[2];
};

// Two particles 0.06 apart at 30 degrees, h = 0.05 (q = 1.2), in a periodic unit box.
Pair pair_at(double speed_0, double speed_1, double mass_1) {
  const double r = 0.06, angle = kPi / 6;
  const double ex = std::cos(angle), ey = std::sin(angle);
  // speed_k along the separation (from 0 towards 1), plus a sideways part
  return Pair{{0.5, 0.5 + r * ex},
              {0.5, 0.5 + r * ey},
              {speed_0 * ex - 0.3 * ey, speed_1 * ex + 0.1 * ey},
              {speed_0 * ey + 0.3 * ex, speed_1 * ey - 0.1 * ex},
              {0.004, mass_1}};
}

SimulationParams pair_params() {
  SimulationParams p;
  p.smoothing_length = 0.05;
  p.fluid.sound_speed = 10.0;
  return p;
}

Particles particles_of(const Pair& pair) {
  Particles p;
  p.resize(2);
  for (std::size_t i = 0; i < 2; ++i) {
    p.x[i] = pair.x[i];
    p.y[i] = pair.y[i];
    p.vx[i] = pair.vx[i];
    p.vy[i] = pair.vy[i];
    p.mass[i] = pair.m[i];
    p.id[i] = static_cast<std::uint32_t>(i);
    p.kind[i] = ParticleKind::fluid;
  }
  return p;
}

/// Density, pressure and acceleration of particle `which` of a pair after the first
/// evaluation (in id order: the simulation sorts by cell).
struct Evaluated {
  double density, pressure, ax, ay, density_rate;
};
Evaluated evaluated(const SimulationParams& params, const Pair& pair, std::uint32_t which) {
  const Simulation sim(params, particles_of(pair));
  const Particles& p = sim.particles();
  const std::size_t i = p.id[0] == which ? 0 : 1;
  return {p.density[i], p.pressure[i], p.ax[i], p.ay[i], p.density_rate[i]};
}

double hand_density(const Pair& pair, double h, std::uint32_t i) {
  const double r = std::hypot(pair.x[0] - pair.x[1], pair.y[0] - pair.y[1]);
  return kSigma / (h * h) * (pair.m[i] * spline_f(0.0) + pair.m[1 - i] * spline_f(r / h));
}

/// grad_0 W_01 by hand.
std::array<double, 2> hand_gradient(const Pair& pair, double h) {
  const double dx = pair.x[0] - pair.x[1], dy = pair.y[0] - pair.y[1];
  const double r = std::hypot(dx, dy);
  const double g = kSigma / (h * h * h) * spline_df(r / h) / r;
  return {g * dx, g * dy};
}

// A pair at rest under (S-15), p = c^2 rho / gamma > 0, is pushed apart:
// a_0 = -m_1 (p_0/rho_0^2 + p_1/rho_1^2) grad_0 W_01, grad_0 W_01 = F (r_0 - r_1) with
// F < 0 (f'(q) < 0). The densities (S-11) and pressures by hand as well, to 1e-14
// relative (measured: below 1e-16); the accelerations to 2e-15 of |a| (measured: 3e-16).
TEST(Oracle, CompressedPairAtRestIsPushedApartByTheHandComputedPressureForce) {
  for (const double mass_1 : {0.004, 0.006}) {  // equal masses, then unequal
    const Pair pair = pair_at(0.0, 0.0, mass_1);
    const SimulationParams params = pair_params();
    const double h = params.smoothing_length, c2 = 100.0;
    const double rho[2] = {hand_density(pair, h, 0), hand_density(pair, h, 1)};
    const auto grad = hand_gradient(pair, h);
    const double term = c2 * rho[0] / (rho[0] * rho[0]) + c2 * rho[1] / (rho[1] * rho[1]);
    const Evaluated got[2] = {evaluated(params, pair, 0), evaluated(params, pair, 1)};
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(got[i].density / rho[i], 1.0, 1e-14);
      EXPECT_NEAR(got[i].pressure / (c2 * rho[i]), 1.0, 1e-14);
    }
    // a_0 = -m_1 T grad, a_1 = +m_0 T grad.
    const double scale = 2e-15 * term * std::hypot(grad[0], grad[1]);
    EXPECT_NEAR(got[0].ax, -pair.m[1] * term * grad[0], scale * pair.m[1]);
    EXPECT_NEAR(got[0].ay, -pair.m[1] * term * grad[1], scale * pair.m[1]);
    EXPECT_NEAR(got[1].ax, pair.m[0] * term * grad[0], scale * pair.m[0]);
    EXPECT_NEAR(got[1].ay, pair.m[0] * term * grad[1], scale * pair.m[0]);
    // Apart: a_0 along r_0 - r_1, a_1 against it.
    const double sx = pair.x[0] - pair.x[1], sy = pair.y[0] - pair.y[1];
    EXPECT_GT(got[0].ax * sx + got[0].ay * sy, 0.0);
    EXPECT_LT(got[1].ax * sx + got[1].ay * sy, 0.0);
  }
}

// Tait (S-16) by hand: p = p0 [(rho/rho0)^gamma - 1], p0 = rho0 c0^2 / gamma, for the
// pair's densities (0.87 and 1.18 with rho0 = 1: p of both signs), gamma 7, c0 10; to
// 1e-14 relative (measured: below 1e-16).
TEST(Oracle, TaitPressureOfAPairIsTheHandComputedValue) {
  const Pair pair = pair_at(0.0, 0.0, 0.006);
  SimulationParams params = pair_params();
  params.fluid.eos = EquationOfState::tait;
  params.fluid.gamma = 7.0;
  const double p0 = 1.0 * 100.0 / 7.0;
  for (std::uint32_t i = 0; i < 2; ++i) {
    const double rho = hand_density(pair, params.smoothing_length, i);
    const double expected = p0 * (std::pow(rho / 1.0, 7.0) - 1.0);
    const Evaluated got = evaluated(params, pair, i);
    EXPECT_NEAR(got.pressure, expected, 1e-14 * std::abs(expected)) << "particle " << i;
  }
}

// The continuity equation (S-3) of an approaching pair: d rho_i/dt = m_j v_ij . grad_i W_ij
// by hand, the same for both (v_ji . grad_j W_ji = v_ij . grad_i W_ij), and positive: the
// pair is compressed. To 1e-14 relative (measured: 1.7e-16, one rounding).
TEST(Oracle, ContinuityRateOfAnApproachingPairIsTheHandComputedValue) {
  const Pair pair = pair_at(0.6, -0.4, 0.006);
  SimulationParams params = pair_params();
  params.fluid.density = DensityMethod::continuity;
  const auto grad = hand_gradient(pair, params.smoothing_length);
  const double v_dot_grad =
      (pair.vx[0] - pair.vx[1]) * grad[0] + (pair.vy[0] - pair.vy[1]) * grad[1];
  ASSERT_GT(v_dot_grad, 0.0);
  for (std::uint32_t i = 0; i < 2; ++i) {
    const double expected = pair.m[1 - i] * v_dot_grad;
    EXPECT_NEAR(evaluated(params, pair, i).density_rate, expected, 1e-14 * expected)
        << "particle " << i;
  }
}

/// Pi_01 of (S-20, S-21) by hand.
double hand_viscosity(const Pair& pair, const SimulationParams& params) {
  const double h = params.smoothing_length;
  const ViscosityParams& v = params.fluid.viscosity;
  const double dx = pair.x[0] - pair.x[1], dy = pair.y[0] - pair.y[1];
  const double v_dot_r = (pair.vx[0] - pair.vx[1]) * dx + (pair.vy[0] - pair.vy[1]) * dy;
  if (v_dot_r >= 0.0) return 0.0;  // receding
  const double mu = h * v_dot_r / (dx * dx + dy * dy + v.eta2 * h * h);
  const double rho_mean = 0.5 * (hand_density(pair, h, 0) + hand_density(pair, h, 1));
  return (-v.alpha * params.fluid.sound_speed * mu + v.beta * mu * mu) / rho_mean;
}

// The artificial viscosity of an approaching pair (1 m/s closing speed along the line of
// centres, sideways motion that does not count): the difference between the pair's
// acceleration with and without viscosity is -m_1 Pi_01 grad_0 W_01, Pi by hand with both
// the alpha c mu and the beta mu^2 term (alpha 1, beta 0 / 0, beta 2 / 1, 2). To 2e-13 of
// the viscous term (measured: 4e-14 of it, the round-off of the pressure part, 150 times
// larger, that the difference cancels).
TEST(Oracle, ViscosityOfAnApproachingPairIsTheHandComputedPi) {
  for (const double mass_1 : {0.004, 0.006}) {
    const Pair pair = pair_at(0.6, -0.4, mass_1);
    for (const auto& [alpha, beta] : {std::array<double, 2>{1.0, 0.0}, {0.0, 2.0}, {1.0, 2.0}}) {
      SimulationParams params = pair_params();
      const Evaluated inviscid = evaluated(params, pair, 0);
      params.fluid.viscosity.alpha = alpha;
      params.fluid.viscosity.beta = beta;
      const double pi = hand_viscosity(pair, params);
      ASSERT_GT(pi, 0.0);
      const auto grad = hand_gradient(pair, params.smoothing_length);
      const Evaluated viscous = evaluated(params, pair, 0);
      const double scale = std::abs(pair.m[1] * pi * grad[0]);
      EXPECT_NEAR(viscous.ax - inviscid.ax, -pair.m[1] * pi * grad[0], 2e-13 * scale)
          << "alpha " << alpha << " beta " << beta;
      EXPECT_NEAR(viscous.ay - inviscid.ay, -pair.m[1] * pi * grad[1], 2e-13 * scale)
          << "alpha " << alpha << " beta " << beta;
    }
  }
}

// A receding pair (the same speeds reversed) feels no viscosity: with and without it the
// acceleration is the same bits.
TEST(Oracle, ViscosityOfARecedingPairIsZero) {
  const Pair pair = pair_at(-0.6, 0.4, 0.006);
  SimulationParams params = pair_params();
  const Evaluated inviscid = evaluated(params, pair, 0);
  params.fluid.viscosity.alpha = 1.0;
  params.fluid.viscosity.beta = 2.0;
  ASSERT_EQ(hand_viscosity(pair, params), 0.0);
  const Evaluated viscous = evaluated(params, pair, 0);
  EXPECT_EQ(viscous.ax, inviscid.ax);
  EXPECT_EQ(viscous.ay, inviscid.ay);
}

/// K_01 of the laminar viscosity (Morris, Fox & Zhu 1997 eq. 8 with mu = rho nu) by hand:
/// nu (rho_0 + rho_1) (r_01 . grad_0 W_01) / (rho_0 rho_1 (r^2 + eta_l^2 h^2)).
double hand_laminar(const Pair& pair, const SimulationParams& params) {
  const double h = params.smoothing_length;
  const double dx = pair.x[0] - pair.x[1], dy = pair.y[0] - pair.y[1];
  const auto grad = hand_gradient(pair, h);
  const double rho0 = hand_density(pair, h, 0), rho1 = hand_density(pair, h, 1);
  return params.fluid.viscosity.kinematic * (rho0 + rho1) * (dx * grad[0] + dy * grad[1]) /
         (rho0 * rho1 * (dx * dx + dy * dy + params.fluid.viscosity.laminar_eta2 * h * h));
}

// The laminar viscosity of a pair, approaching and receding alike (it acts on any relative
// motion, sideways too): the difference of each particle's acceleration with and without
// it is +m_1 K v_01 on particle 0 and -m_0 K v_01 on particle 1, K < 0 by hand (so both
// slow down relative to each other, and m_0 a_0 + m_1 a_1 = 0), and the heating rate is
// -m_0 m_1 K |v_01|^2 > 0. Equal and unequal masses; to 1e-12 of the viscous term
// (measured: 1.4e-14 of it, the round-off of the pressure part that the difference
// cancels); the heating to 1e-13 relative (measured: below 1e-15).
TEST(Oracle, LaminarViscosityOfAPairIsTheHandComputedMorrisTerm) {
  for (const double speed : {0.6, -0.6}) {
    for (const double mass_1 : {0.004, 0.006}) {
      const Pair pair = pair_at(speed, -speed, mass_1);
      SimulationParams params = pair_params();
      const Evaluated inviscid[2] = {evaluated(params, pair, 0), evaluated(params, pair, 1)};
      params.fluid.viscosity.kinematic = 0.05;
      params.fluid.viscosity.laminar_eta2 = 0.02;  // not the default: the sweep must read it
      const double k = hand_laminar(pair, params);
      ASSERT_LT(k, 0.0);
      const double dvx = pair.vx[0] - pair.vx[1], dvy = pair.vy[0] - pair.vy[1];
      const Evaluated viscous[2] = {evaluated(params, pair, 0), evaluated(params, pair, 1)};
      const double scale = std::abs(k) * std::hypot(dvx, dvy) * 0.006;
      SCOPED_TRACE(::testing::Message() << "speed " << speed << ", mass " << mass_1);
      EXPECT_NEAR(viscous[0].ax - inviscid[0].ax, pair.m[1] * k * dvx, 1e-12 * scale);
      EXPECT_NEAR(viscous[0].ay - inviscid[0].ay, pair.m[1] * k * dvy, 1e-12 * scale);
      EXPECT_NEAR(viscous[1].ax - inviscid[1].ax, -pair.m[0] * k * dvx, 1e-12 * scale);
      EXPECT_NEAR(viscous[1].ay - inviscid[1].ay, -pair.m[0] * k * dvy, 1e-12 * scale);
      const Simulation sim(params, particles_of(pair));
      const double heating = -pair.m[0] * pair.m[1] * k * (dvx * dvx + dvy * dvy);
      EXPECT_NEAR(sim.state().heating_rate, heating, 1e-13 * heating);
    }
  }
}

// ---------------------------------------------------------------------------------------
// The wall force across a periodic edge.

// A bottom wall (spacing 0.02) in a box periodic along x, and one fluid particle 0.015
// above it, near the left edge, in the middle, and near the right edge: its acceleration
// is the sum over the wall particles of (S-22), a = D [(r0/r)^p1 - (r0/r)^p2] r_vec / r^2
// for r < r0 = 0.03, with r_vec the minimum image along x, worked out here. To 1e-14 of
// |a| (measured: 2.4e-15). At 0.003 and 0.503 (the same place relative to the wall's
// particles) the acceleration is the same.
TEST(Oracle, WallForceAcrossThePeriodicEdgeIsTheMinimumImageSum) {
  SimulationParams params;
  params.domain.periodic_y = false;
  params.smoothing_length = 0.02;
  params.walls.strength = 1.0;
  params.walls.cutoff = 0.03;
  WallLayout layout;
  layout.spacing = 0.02;
  layout.bottom = true;
  const std::vector<WallPoint> walls = wall_points(params.domain, layout);
  std::vector<std::array<double, 2>> found;
  for (const double x : {0.003, 0.503, 0.997, 0.013}) {
    const double y = 0.015;
    Particles p;
    p.resize(1);
    p.x[0] = x;
    p.y[0] = y;
    p.mass[0] = 4e-4;
    p.kind[0] = ParticleKind::fluid;
    append_walls(p, walls, 4e-4, 1.0);
    const Simulation sim(params, p);
    double ax = 0.0, ay = 0.0;
    for (const WallPoint& w : walls) {
      const double dx = std::remainder(x - w[0], 1.0), dy = y - w[1];
      const double r = std::hypot(dx, dy);
      if (r >= params.walls.cutoff) continue;
      const double ratio = params.walls.cutoff / r;
      const double factor = (std::pow(ratio, 12.0) - std::pow(ratio, 4.0)) / (r * r);
      ax += factor * dx;
      ay += factor * dy;
    }
    ASSERT_GT(ay, 1.0);
    const Particles& q = sim.particles();
    const std::size_t i = q.kind[0] == ParticleKind::fluid ? 0 : q.size() - 1;
    ASSERT_EQ(q.kind[i], ParticleKind::fluid);
    EXPECT_NEAR(q.ax[i], ax, 1e-14 * ay) << "x " << x;
    EXPECT_NEAR(q.ay[i], ay, 1e-14 * ay) << "x " << x;
    found.push_back({q.ax[i], q.ay[i]});
  }
  EXPECT_NEAR(found[0][0], found[1][0], 1e-14 * found[0][1]);
  EXPECT_NEAR(found[0][1], found[1][1], 1e-14 * found[0][1]);
}

}  // namespace
}  // namespace sph

// The known failures of the method, each asserted to happen (docs/VALIDATION.md "Where
// methods fail" shows the same failures as figures, from scripts/validate.sh). Each test
// runs the failing case beside the one that does not fail, so it also states the cure.
// Small lattices and short times: the whole file runs in seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core_fixtures.hpp"

namespace sph {
namespace {

/// Distance from each particle to its nearest other particle, over dx (periodic unit box).
std::vector<double> nearest_over_dx(const Particles& p, double dx) {
  std::vector<double> out(p.size(), 1e300);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      const double ddx = std::remainder(p.x[i] - p.x[j], 1.0);
      const double ddy = std::remainder(p.y[i] - p.y[j], 1.0);
      out[i] = std::min(out[i], std::hypot(ddx, ddy) / dx);
    }
  }
  return out;
}

/// Share of particles whose nearest neighbour is closer than dx / 2 (paired or clumped).
double paired_fraction(const Particles& p, double dx) {
  const auto nn = nearest_over_dx(p, dx);
  return static_cast<double>(
             std::count_if(nn.begin(), nn.end(), [](double d) { return d < 0.5; })) /
         static_cast<double>(nn.size());
}

double max_speed(const Particles& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s = std::max(s, std::hypot(p.vx[i], p.vy[i]));
  return s;
}

/// Runs to t_end or until diverged; returns the largest (E(t) - E(0)) / KE(0) seen and
/// whether the run diverged.
struct Growth {
  double max_gain = 0.0;
  bool diverged = false;
};
Growth energy_growth(Simulation& sim) {
  const Diagnostics start = sim.diagnostics();
  Growth g;
  while (sim.time() < sim.params().time.t_end * (1.0 - 1e-12)) {
    if (sim.step() != StepStatus::ok) {
      g.diverged = true;
      break;
    }
    const Diagnostics d = sim.diagnostics();
    g.max_gain = std::max(g.max_gain, (d.total_energy - start.total_energy) / start.kinetic_energy);
  }
  return g;
}

// 1. Explicit Euler (S-23a,b) amplifies every oscillation by sqrt(1 + (omega dt)^2) per step,
// so on the inviscid Taylor-Green vortex it gains energy without bound. Criterion: at
// cfl 0.1 on 20 x 20 particles, by t = 0.3 Euler either diverges or gains more than 10% of
// KE(0); leapfrog (symplectic) on the same run stays within 1%.
TEST(FailureModes, ExplicitEulerGainsEnergyOnAnInviscidFlow) {
  for (const Integrator integrator : {Integrator::euler, Integrator::leapfrog}) {
    testing::State s =
        testing::lattice_state(1.0, 1.0, 0.05, testing::taylor_green, 0.0, Lattice::square, 1.3);
    s.params.threads = 1;
    s.params.time.integrator = integrator;
    s.params.time.cfl = 0.1;
    s.params.time.t_end = 0.3;
    Simulation sim(s.params, s.particles);
    const Growth g = energy_growth(sim);
    if (integrator == Integrator::euler) {
      EXPECT_TRUE(g.diverged || g.max_gain > 0.1) << "gain " << g.max_gain;
    } else {
      EXPECT_FALSE(g.diverged);
      EXPECT_LT(std::abs(g.max_gain), 0.01);
    }
  }
}

// 2. Tensile instability: Tait (S-16) has p = 0 at rho0, so the low-pressure vortex cores of
// the Taylor-Green vortex are under tension (p < 0), where the symmetric pressure term
// attracts particles and they clump. Criterion: 30 x 30, h/dx 1.2, t = 0.5: with Tait
// (gamma 7) more than 10% of the particles have a neighbour closer than dx/2; with the
// isothermal EOS (S-15), whose background pressure c^2 rho0 keeps p > 0, fewer than 1%.
// (h/dx 1.2: at 1.3 the isothermal lattice is itself unstable, test 4.)
TEST(FailureModes, TaitNegativePressureClumpsParticles) {
  for (const EquationOfState eos : {EquationOfState::tait, EquationOfState::isothermal}) {
    testing::State s = testing::lattice_state(1.0, 1.0, 1.0 / 30, testing::taylor_green, 0.0,
                                              Lattice::square, 1.2);
    s.params.threads = 1;
    s.params.fluid.eos = eos;
    s.params.fluid.gamma = eos == EquationOfState::tait ? 7.0 : 1.0;
    s.params.time.t_end = 0.5;
    Simulation sim(s.params, s.particles);
    ASSERT_TRUE(testing::run_to_end(sim)) << sim.divergence_reason();
    const double paired = paired_fraction(sim.particles(), 1.0 / 30);
    if (eos == EquationOfState::tait) {
      EXPECT_GT(paired, 0.10);
    } else {
      EXPECT_LT(paired, 0.01);
    }
  }
}

// 3. Pairing instability: with h/dx = 2.5 the nearest neighbours sit at q = 0.4, inside the
// cubic spline's inflection point (q = 2/3) where its gradient falls to zero, so the
// repulsion between close particles weakens and they pair up. Criterion: a 30 x 30
// Taylor-Green lattice jittered by 5% of dx, t = 0.3: more than 20% of the particles are
// paired (neighbour closer than dx/2) at h/dx 2.5, fewer than 1% at h/dx 1.2.
TEST(FailureModes, LargeSmoothingLengthPairsParticles) {
  for (const double h_over_dx : {2.5, 1.2}) {
    testing::State s = testing::lattice_state(1.0, 1.0, 1.0 / 30, testing::taylor_green, 0.05,
                                              Lattice::square, h_over_dx);
    s.params.threads = 1;
    s.params.time.t_end = 0.3;
    Simulation sim(s.params, s.particles);
    ASSERT_TRUE(testing::run_to_end(sim)) << sim.divergence_reason();
    const double paired = paired_fraction(sim.particles(), 1.0 / 30);
    if (h_over_dx > 2.0) {
      EXPECT_GT(paired, 0.20);
    } else {
      EXPECT_LT(paired, 0.01);
    }
  }
}

// The cure of 3: a Wendland kernel (Wendland 1995) has a non-negative Fourier transform, so
// it has no pairing instability (Dehnen & Aly 2012). The same case at h/dx = 2.5: the spline
// pairs more than 20%, C2 and C4 fewer than a quarter of the spline's share and under 5%
// (measured 2.4% and 4.4%: particles the stagnation points press together, not pairs).
TEST(FailureModes, WendlandKernelsDoNotPairAtLargeSmoothingLength) {
  double share[3] = {0.0, 0.0, 0.0};
  int k = 0;
  for (const KernelKind kernel :
       {KernelKind::cubic_spline, KernelKind::wendland_c2, KernelKind::wendland_c4}) {
    testing::State s = testing::lattice_state(1.0, 1.0, 1.0 / 30, testing::taylor_green, 0.05,
                                              Lattice::square, 2.5, kernel);
    s.params.threads = 1;
    s.params.time.t_end = 0.3;
    Simulation sim(s.params, s.particles);
    ASSERT_TRUE(testing::run_to_end(sim)) << sim.divergence_reason();
    share[k++] = paired_fraction(sim.particles(), 1.0 / 30);
  }
  EXPECT_GT(share[0], 0.20);
  for (const double wendland : {share[1], share[2]}) {
    EXPECT_LT(wendland, 0.05);
    EXPECT_LT(wendland, 0.25 * share[0]);
  }
}

// 4. Found here: the square lattice at rest under (S-15)'s background pressure c^2 rho0 is
// unstable at h/dx = 1.3 and stable at 1.2. Criterion: 20 x 20 at rest, jitter 0.1% of dx,
// c = 10, t = 1: the largest speed grows past 10 times that of the same run at h/dx = 1.2.
TEST(FailureModes, SquareLatticeAtRestIsUnstableAtHOverDx13) {
  double speed[2] = {0.0, 0.0};
  int k = 0;
  for (const double h_over_dx : {1.3, 1.2}) {
    testing::State s =
        testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest, 0.001, Lattice::square, h_over_dx);
    s.params.threads = 1;
    s.params.time.t_end = 1.0;
    Simulation sim(s.params, s.particles);
    ASSERT_TRUE(testing::run_to_end(sim)) << sim.divergence_reason();
    speed[k++] = max_speed(sim.particles());
  }
  EXPECT_GT(speed[0], 10.0 * speed[1]) << "h/dx 1.3: " << speed[0] << ", 1.2: " << speed[1];
}

// The divergence detector ends a run at the first bad step and names the particle and the
// cause: a non-finite velocity (here set by hand on one particle of a lattice at rest)
// gives "non-finite state at particle <id>" of a particle that is non-finite; a particle moved by
// 0.3 dx gives a density outside a band of 1e-3 about rho0, while the default band (0.5) lets the
// same state run. The message is the same on 1 and 2 threads.
TEST(Divergence, DetectorNamesTheParticleAndTheCause) {
  std::string band_reason_one_thread;
  for (const int threads : {1, 2}) {
    testing::State s = testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest);
    s.params.threads = threads;
    s.params.min_particles_per_thread = 1;  // 400 particles on 2 threads
    testing::State bad = s;
    bad.particles.vx[57] = std::numeric_limits<double>::infinity();
    Simulation non_finite(bad.params, bad.particles);
    EXPECT_EQ(non_finite.step(), StepStatus::diverged);
    // The infinity spreads to the neighbours' densities within the step; the message names
    // the first non-finite particle in memory order, and that particle is non-finite.
    const std::string reason = non_finite.divergence_reason();
    const std::string tag = "non-finite state at particle ";
    const std::size_t at = reason.find(tag);
    ASSERT_NE(at, std::string::npos) << reason;
    const auto named = static_cast<std::uint32_t>(std::stoul(reason.substr(at + tag.size())));
    const Particles& q = non_finite.particles();
    bool found = false;
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q.id[i] != named) continue;
      found = true;
      EXPECT_FALSE(std::isfinite(q.x[i]) && std::isfinite(q.vx[i]) && std::isfinite(q.ax[i]) &&
                   std::isfinite(q.y[i]) && std::isfinite(q.vy[i]) && std::isfinite(q.ay[i]) &&
                   std::isfinite(q.density[i]))
          << reason;
    }
    EXPECT_TRUE(found) << reason;

    testing::State moved = s;
    moved.particles.x[57] += 0.3 * 0.05;
    Simulation loose(moved.params, moved.particles);
    EXPECT_EQ(loose.step(), StepStatus::ok) << loose.divergence_reason();
    moved.params.divergence.max_density_deviation = 1e-3;
    Simulation tight(moved.params, moved.particles);
    EXPECT_EQ(tight.step(), StepStatus::diverged);
    EXPECT_NE(tight.divergence_reason().find("left the band"), std::string::npos)
        << tight.divergence_reason();
    if (threads == 1) {
      band_reason_one_thread = tight.divergence_reason();
    } else {
      EXPECT_EQ(tight.divergence_reason(), band_reason_one_thread);
    }
  }
}

}  // namespace
}  // namespace sph

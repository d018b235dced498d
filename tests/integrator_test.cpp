// Observed order of accuracy of each integrator on a smooth problem.
#include <gtest/gtest.h>

#include <cmath>

#include "core_fixtures.hpp"

namespace sph {
namespace {

// Final state of a smooth, compressible multi-mode flow on a 20 x 20 periodic lattice,
// advanced to t = 0.05 with a fixed step dt (cfl chosen to give that dt).
Particles run_with_dt(Integrator integrator, DensityMethod method, double dt) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.05, testing::several_modes);
  s.params.fluid.sound_speed = 2.0;
  s.params.fluid.density = method;
  s.params.time.integrator = integrator;
  s.params.time.t_end = 0.05;
  s.params.time.cfl = dt * s.params.fluid.sound_speed / s.params.smoothing_length;
  Simulation sim(s.params, s.particles);
  EXPECT_TRUE(testing::run_to_end(sim));
  // In id order, so that runs whose memory order (the cell sort) differs compare.
  Particles p = sim.particles();
  std::vector<std::uint32_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    by_id[p.id[i]] = static_cast<std::uint32_t>(i);
  p.permute(by_id);
  return p;
}

double max_difference(const Particles& a, const Particles& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    e = std::max(e, std::abs(std::remainder(a.x[i] - b.x[i], 1.0)));
    e = std::max(e, std::abs(std::remainder(a.y[i] - b.y[i], 1.0)));
    e = std::max(e, std::abs(a.vx[i] - b.vx[i]) * 0.05);  // velocity error over t_end
    e = std::max(e, std::abs(a.vy[i] - b.vy[i]) * 0.05);
  }
  return e;
}

struct OrderCase {
  Integrator integrator;
  double expected_order;
};

// Error against a reference run with a 64 times smaller step of the same method, at
// dt = 2.5e-3, 1.25e-3, 6.25e-4; the observed order log2(e(dt)/e(dt/2)) must lie within
// 0.25 of the expected order. Expected: Euler (S-23a,b) 1; predictor-corrector (S-24)
// and leapfrog 2. Modified Euler (S-23c,d) advances v by Euler (v+ = v + a dt): its
// velocity, and through it the position, is only first-order accurate, so it is 1 too
// (for a harmonic oscillator its step matrix has determinant 1 + dt^2/2).
TEST(Integrator, ObservedOrderOfAccuracy) {
  for (const DensityMethod method : {DensityMethod::summation, DensityMethod::continuity}) {
    for (const OrderCase c :
         {OrderCase{Integrator::euler, 1.0}, OrderCase{Integrator::modified_euler, 1.0},
          OrderCase{Integrator::predictor_corrector, 2.0}, OrderCase{Integrator::leapfrog, 2.0}}) {
      const double dt = 2.5e-3;
      const Particles reference = run_with_dt(c.integrator, method, dt / 64);
      const double e1 = max_difference(run_with_dt(c.integrator, method, dt), reference);
      const double e2 = max_difference(run_with_dt(c.integrator, method, dt / 2), reference);
      const double e3 = max_difference(run_with_dt(c.integrator, method, dt / 4), reference);
      const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
      EXPECT_NEAR(order12, c.expected_order, 0.25)
          << to_string(c.integrator) << " " << to_string(method) << " errors " << e1 << " " << e2
          << " " << e3;
      EXPECT_NEAR(order23, c.expected_order, 0.25)
          << to_string(c.integrator) << " " << to_string(method);
    }
  }
}

// The fixed Courant step is cfl h / c (S-25), and the last step lands on t_end exactly.
TEST(Integrator, CourantStepAndEndTime) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.05, testing::several_modes);
  s.params.time.t_end = 0.01;
  Simulation sim(s.params, s.particles);
  const double courant = 0.25 * s.params.smoothing_length / s.params.fluid.sound_speed;
  EXPECT_DOUBLE_EQ(sim.next_dt(), courant);
  ASSERT_TRUE(testing::run_to_end(sim));
  EXPECT_DOUBLE_EQ(sim.time(), 0.01);
  EXPECT_EQ(sim.step_count(), static_cast<std::int64_t>(std::ceil(0.01 / courant - 1e-9)));
}

// The adaptive step obeys the force criterion dt <= 0.25 sqrt(h/|a|) (S-25), so it never
// records a violation; a fixed step far too large for the accelerations records many.
TEST(Integrator, ForceCriterionAndViolations) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.05, testing::several_modes, 0.3);
  s.params.time.adaptive = true;
  s.params.time.cfl = 2.0;
  Simulation adaptive(s.params, s.particles);
  for (int k = 0; k < 20; ++k) {
    double max_a = 0.0;
    const Particles& p = adaptive.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      max_a = std::max(max_a, std::hypot(p.ax[i], p.ay[i]));
    const double bound = 0.25 * std::sqrt(s.params.smoothing_length / max_a);
    EXPECT_LE(adaptive.next_dt(), bound * (1 + 1e-12));
    ASSERT_EQ(adaptive.step(), StepStatus::ok);
    EXPECT_EQ(adaptive.last_force_violations(), 0);
  }
  s.params.time.adaptive = false;
  s.params.time.cfl = 0.25;
  s.params.time.force_factor = 0.01;  // a bound 25 times stricter than (S-25)'s 0.25
  Simulation fixed(s.params, s.particles);
  ASSERT_EQ(fixed.step(), StepStatus::ok);
  EXPECT_GT(fixed.last_force_violations(), 0);
  EXPECT_EQ(fixed.steps_with_violations(), 1);
}

// Where the force criterion binds, the adaptive step is that bound, not merely below it:
// dt = force_factor sqrt(h / max_i |a_i|) (S-25). A lattice at rest in a periodic box under
// a body force g along x falls freely: by symmetry the pressure forces cancel, so every
// |a_i| = |g| (to round-off) and the bound is 0.25 sqrt(h / g). Both sides of h / |a| = 1
// (4 and 1/4), where sqrt(h / |a|) and h / |a| differ by a factor of 2 either way, with the
// Courant step cfl h / c (1.5 here, c = 0.01) far above the bound. Tolerance 1e-12 relative:
// the bound is one square root of the particles' largest |a|, recomputed here the same way.
TEST(Integrator, AdaptiveStepEqualsTheForceBoundWhereItBinds) {
  for (const double h_over_a : {4.0, 0.25}) {
    testing::State s = testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest);
    const double h = s.params.smoothing_length;
    s.params.fluid.sound_speed = 0.01;  // Courant step 0.25 h / c = 25 h: never the binding one
    s.params.fluid.gravity_x = h / h_over_a;
    s.params.time.adaptive = true;
    s.params.time.t_end = 100.0;
    Simulation sim(s.params, s.particles);
    for (int k = 0; k < 3; ++k) {
      double max_a = 0.0;
      const Particles& p = sim.particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        max_a = std::max(max_a, std::hypot(p.ax[i], p.ay[i]));
      ASSERT_NEAR(max_a, s.params.fluid.gravity_x, 1e-9 * s.params.fluid.gravity_x);
      const double bound = 0.25 * std::sqrt(h / max_a);
      ASSERT_LT(bound, 0.5 * 0.25 * h / s.params.fluid.sound_speed);  // the force bound binds
      EXPECT_NEAR(sim.next_dt(), bound, 1e-12 * bound) << "h/|a| = " << h_over_a;
      ASSERT_EQ(sim.step(), StepStatus::ok);
      EXPECT_NEAR(sim.last_dt(), bound, 1e-12 * bound) << "h/|a| = " << h_over_a;
      EXPECT_EQ(sim.last_force_violations(), 0);
    }
  }
}

}  // namespace
}  // namespace sph

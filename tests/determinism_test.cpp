// Results are bit-identical for any thread count (pair loops are gathers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "core_fixtures.hpp"

namespace sph {
namespace {

Particles run(int threads, Integrator integrator, bool viscous) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.02, testing::several_modes, 0.15);
  s.params.threads = threads;
  s.params.min_particles_per_thread = 1;  // every requested thread, however few particles
  s.params.time.integrator = integrator;
  if (viscous) {
    s.params.fluid.viscosity.alpha = 0.5;
    s.params.fluid.density = DensityMethod::continuity;
  }
  Simulation sim(s.params, s.particles);
  for (int k = 0; k < 30; ++k)
    EXPECT_EQ(sim.step(), StepStatus::ok);
  return sim.particles();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// 2500 particles, 30 steps: every array is bitwise equal on 1, 2 and 3 threads.
TEST(Determinism, SameBitsOnOneTwoAndThreeThreads) {
  for (const Integrator integrator : {Integrator::leapfrog, Integrator::predictor_corrector}) {
    for (const bool viscous : {false, true}) {
      const Particles one = run(1, integrator, viscous);
      for (const int threads : {2, 3}) {
        const Particles many = run(threads, integrator, viscous);
        EXPECT_EQ(one.id, many.id);
        EXPECT_TRUE(same_bits(one.x, many.x)) << threads << " threads";
        EXPECT_TRUE(same_bits(one.y, many.y));
        EXPECT_TRUE(same_bits(one.vx, many.vx));
        EXPECT_TRUE(same_bits(one.vy, many.vy));
        EXPECT_TRUE(same_bits(one.density, many.density));
        EXPECT_TRUE(same_bits(one.ax, many.ax));
      }
    }
  }
}

// sph-render lends a core to its frames by running some steps on fewer threads
// (Simulation::set_active_threads). Changing the count from step to step, with shifting and
// artificial viscosity on, gives the bits of a 1-thread run; the count is clamped to the run's.
TEST(Determinism, ThreadCountMayChangeBetweenSteps) {
  auto run_switching = [](bool switching) {
    testing::State s = testing::lattice_state(1.0, 1.0, 0.02, testing::several_modes, 0.15);
    s.params.threads = switching ? 3 : 1;
    s.params.min_particles_per_thread = 1;
    s.params.fluid.viscosity.alpha = 0.5;
    s.params.shifting.coefficient = 4.0;
    Simulation sim(s.params, s.particles);
    const int counts[] = {1, 3, 2, 0, 7};
    for (int k = 0; k < 30; ++k) {
      if (switching) {
        sim.set_active_threads(counts[k % 5]);
        EXPECT_EQ(sim.active_threads(), std::clamp(counts[k % 5] <= 0 ? 3 : counts[k % 5], 1, 3));
        EXPECT_EQ(sim.threads(), 3);
      }
      EXPECT_EQ(sim.step(), StepStatus::ok);
    }
    return sim.particles();
  };
  const Particles one = run_switching(false), switched = run_switching(true);
  EXPECT_TRUE(same_bits(one.x, switched.x));
  EXPECT_TRUE(same_bits(one.y, switched.y));
  EXPECT_TRUE(same_bits(one.vx, switched.vx));
  EXPECT_TRUE(same_bits(one.vy, switched.vy));
  EXPECT_TRUE(same_bits(one.density, switched.density));
}

// A run uses at most one thread per min_particles_per_thread particles (at least one), so
// that small runs do not pay a fork and a barrier per pass: 400 particles ask for 2 threads
// and get 1 at the default 1024 per thread, 2 at 200 per thread, and 3 threads at 200 per
// thread get 2. Any count is valid since the bits do not depend on it.
TEST(Determinism, SmallRunsUseFewerThreads) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.05, testing::at_rest);
  ASSERT_EQ(s.particles.size(), 400u);
  auto threads_used = [&](int threads, int per_thread) {
    testing::State t = s;
    t.params.threads = threads;
    t.params.min_particles_per_thread = per_thread;
    return Simulation(t.params, t.particles).threads();
  };
  EXPECT_EQ(SimulationParams{}.min_particles_per_thread, 1024);
  EXPECT_EQ(threads_used(2, 1024), 1);
  EXPECT_EQ(threads_used(2, 200), 2);
  EXPECT_EQ(threads_used(3, 200), 2);
  EXPECT_EQ(threads_used(1, 1), 1);
  EXPECT_GE(threads_used(0, 1), 1);  // the OpenMP default
  EXPECT_THROW(threads_used(2, 0), std::invalid_argument);
  EXPECT_THROW(threads_used(-1, 1024), std::invalid_argument);
}

}  // namespace
}  // namespace sph

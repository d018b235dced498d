// Results are bit-identical for any thread count (pair loops are gathers).
#include <gtest/gtest.h>

#include <cstring>

#include "core_fixtures.hpp"

namespace sph {
namespace {

Particles run(int threads, Integrator integrator, bool viscous) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.02, testing::several_modes, 0.15);
  s.params.threads = threads;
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

}  // namespace
}  // namespace sph

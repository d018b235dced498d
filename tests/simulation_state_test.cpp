// Save-restore-compare of the whole core state (SPlisHSPlasH's habit): a Simulation rebuilt
// from state() at step K and stepped on to step N is bitwise the one that never stopped,
// for every integrator and both density methods, and a state the core could not have
// produced is refused.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>

#include "core_fixtures.hpp"

namespace sph {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_same(const SimulationState& a, const SimulationState& b, const std::string& what) {
  const Particles& p = a.particles;
  const Particles& q = b.particles;
  EXPECT_EQ(p.id, q.id) << what;
  EXPECT_EQ(p.kind, q.kind) << what;
  EXPECT_TRUE(same_bits(p.x, q.x)) << what;
  EXPECT_TRUE(same_bits(p.y, q.y)) << what;
  EXPECT_TRUE(same_bits(p.vx, q.vx)) << what;
  EXPECT_TRUE(same_bits(p.vy, q.vy)) << what;
  EXPECT_TRUE(same_bits(p.ax, q.ax)) << what;
  EXPECT_TRUE(same_bits(p.ay, q.ay)) << what;
  EXPECT_TRUE(same_bits(p.mass, q.mass)) << what;
  EXPECT_TRUE(same_bits(p.density, q.density)) << what;
  EXPECT_TRUE(same_bits(p.pressure, q.pressure)) << what;
  EXPECT_TRUE(same_bits(p.density_rate, q.density_rate)) << what;
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof a.time), 0) << what;
  EXPECT_EQ(a.steps, b.steps) << what;
  EXPECT_EQ(a.last_dt, b.last_dt) << what;
  EXPECT_EQ(a.dissipated_energy, b.dissipated_energy) << what;
  EXPECT_EQ(a.heating_rate, b.heating_rate) << what;
  EXPECT_EQ(a.force_evaluations, b.force_evaluations) << what;
  EXPECT_EQ(a.last_force_violations, b.last_force_violations) << what;
  EXPECT_EQ(a.steps_with_violations, b.steps_with_violations) << what;
}

testing::State viscous_state(Integrator integrator, DensityMethod density) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.04, testing::several_modes, 0.15);
  s.params.time.integrator = integrator;
  s.params.fluid.density = density;
  s.params.fluid.viscosity.alpha = 0.5;  // heating_rate and dissipated_energy in play
  s.params.time.adaptive = true;         // dt from the accelerations: a(n) must survive
  return s;
}

// Stopped at step 7 and rebuilt from its state: after 13 more steps
// every array and counter is bitwise the uninterrupted run's.
TEST(SimulationState, RestoredRunIsBitIdenticalForEveryIntegratorAndDensityMethod) {
  for (const Integrator integrator : {Integrator::euler, Integrator::modified_euler,
                                      Integrator::predictor_corrector, Integrator::leapfrog}) {
    for (const DensityMethod density : {DensityMethod::summation, DensityMethod::continuity}) {
      const std::string what =
          std::string(to_string(integrator)) + " / " + std::string(to_string(density));
      const testing::State s = viscous_state(integrator, density);
      Simulation straight(s.params, s.particles);
      Simulation first(s.params, s.particles);
      for (int k = 0; k < 7; ++k)
        ASSERT_EQ(first.step(), StepStatus::ok) << what;
      Simulation resumed(s.params, first.state());
      expect_same(resumed.state(), first.state(), what + " at the restore");
      for (int k = 0; k < 20; ++k)
        ASSERT_EQ(straight.step(), StepStatus::ok) << what;
      for (int k = 7; k < 20; ++k)
        ASSERT_EQ(resumed.step(), StepStatus::ok) << what;
      expect_same(straight.state(), resumed.state(), what);
    }
  }
}

// Each kind of damage a restore must refuse, rather than run on from.
TEST(SimulationState, InconsistentStatesAreRefused) {
  const testing::State s = viscous_state(Integrator::leapfrog, DensityMethod::summation);
  const SimulationState good = Simulation(s.params, s.particles).state();
  const auto refused = [&](auto damage) {
    SimulationState bad = good;
    damage(bad);
    EXPECT_THROW(Simulation(s.params, bad), std::invalid_argument);
  };
  refused([](SimulationState& b) { b.particles.vx.pop_back(); });
  refused([](SimulationState& b) { b.particles.id[0] = b.particles.id[1]; });
  refused([](SimulationState& b) { b.particles.id[0] = 1u << 30; });
  refused([](SimulationState& b) { b.particles.kind[3] = static_cast<ParticleKind>(7); });
  refused([](SimulationState& b) { b.particles.density[2] = std::nan(""); });
  refused([](SimulationState& b) { b.steps = -1; });
  refused([](SimulationState& b) { b.time = -1.0; });
  refused([](SimulationState& b) { b.particles = Particles(); });
  EXPECT_NO_THROW(Simulation(s.params, good));
}

}  // namespace
}  // namespace sph

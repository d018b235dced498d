// Save-restore-compare of the whole core state (SPlisHSPlasH's habit): a Simulation rebuilt
// from state() at step K and stepped on to step N is bitwise the one that never stopped,
// for every integrator and both density methods, and a state the core could not have
// produced is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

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

// A smoothing length tiny against the box (a crafted checkpoint's, or a scene's) is refused
// with a message naming it, before the grid is allocated: 65536^2 cells would overflow.
// InitialDensity::given keeps the densities the caller set (a scene's initial.density), and
// refuses one that no equation of state can take: zero, negative or not finite.
TEST(SimulationState, GivenInitialDensityMustBeFiniteAndPositive) {
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    testing::State s =
        testing::lattice_state(1.0, 1.0, 0.1, testing::taylor_green, 0.0, Lattice::square, 1.3);
    s.params.fluid.density = DensityMethod::continuity;
    s.params.fluid.initial_density = InitialDensity::given;
    std::fill(s.particles.density.begin(), s.particles.density.end(), 1.01);
    const Simulation kept(s.params, s.particles);
    for (const double rho : kept.particles().density)
      EXPECT_EQ(rho, 1.01);
    s.particles.density[7] = bad;
    EXPECT_THROW(Simulation(s.params, s.particles), std::invalid_argument) << bad;
  }
}

TEST(SimulationState, SmoothingLengthGivingTooManyCellsIsRefused) {
  testing::State s = viscous_state(Integrator::leapfrog, DensityMethod::summation);
  const SimulationState good = Simulation(s.params, s.particles).state();
  s.params.smoothing_length = 0.0015258672648066345 * 0.01;
  for (int restored = 0; restored < 2; ++restored) {
    try {
      if (restored) {
        Simulation(s.params, good);
      } else {
        Simulation(s.params, s.particles);
      }
      ADD_FAILURE() << "accepted, restored " << restored;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("smoothing_length"), std::string::npos) << e.what();
    }
  }
}

// kParticleFields lists every array of Particles once: resize() reaches each, permute()
// reorders each, and the struct holds no array the list misses.
TEST(SimulationState, ParticleFieldsListEveryArrayOnce) {
  int fields = 0;
  for_each_particle_field([&](const auto&) { ++fields; });
  EXPECT_EQ(sizeof(Particles), static_cast<std::size_t>(fields) * sizeof(std::vector<double>));
  Particles p;
  p.resize(3);
  std::set<const void*> arrays;
  for_each_particle_field([&](const auto& field) {
    auto& values = p.*field.member;
    EXPECT_EQ(values.size(), 3u) << field.name;
    arrays.insert(&values);
    for (std::size_t i = 0; i < 3; ++i)
      values[i] = static_cast<typename std::decay_t<decltype(values)>::value_type>(i);
  });
  EXPECT_EQ(arrays.size(), static_cast<std::size_t>(fields));
  p.permute({2, 0, 1});
  for_each_particle_field([&](const auto& field) {
    const auto& values = p.*field.member;
    EXPECT_EQ(static_cast<int>(values[0]), 2) << field.name;
    EXPECT_EQ(static_cast<int>(values[1]), 0) << field.name;
  });
  // The step-to-step state a sort carries along, and what an evaluation recomputes.
  std::string kept;
  for_each_particle_field([&](const auto& field) {
    if (field.evaluation == FieldEvaluation::keeps) kept.append(field.name).append(" ");
  });
  EXPECT_EQ(kept, "x y vx vy mass kind id dye ");
}

}  // namespace
}  // namespace sph

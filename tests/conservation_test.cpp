// Conservation of momentum and energy (METHOD.md "Energy: what conserved means here").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core_fixtures.hpp"
#include "sph/conservation.hpp"

namespace sph {
namespace {

const Integrator kIntegrators[] = {Integrator::euler, Integrator::modified_euler,
                                   Integrator::predictor_corrector, Integrator::leapfrog};

/// The viscous terms of a run: none, artificial (alpha 0.5, beta 1) or laminar (nu 0.01,
/// Morris et al. 1997).
enum class Viscous { none, artificial, laminar };
const char* name_of(Viscous v) {
  return v == Viscous::none ? "inviscid" : v == Viscous::artificial ? "artificial" : "laminar";
}
void set_viscosity(SimulationParams& params, Viscous v) {
  if (v == Viscous::artificial) {
    params.fluid.viscosity.alpha = 0.5;
    params.fluid.viscosity.beta = 1.0;
  }
  if (v == Viscous::laminar) params.fluid.viscosity.kinematic = 0.01;
}

double momentum_scale(const Particles& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s += p.mass[i] * std::hypot(p.vx[i], p.vy[i]);
  return s;
}

// Pair forces are antisymmetric, so total momentum is conserved to round-off by every
// integrator, without viscosity, with the artificial and with the laminar one, with either
// density method: the drift after 60 steps of a jittered multi-mode flow stays below 1e-13
// of sum m |v|.
TEST(Conservation, MomentumToRoundOffForEveryIntegrator) {
  for (const Integrator integrator : kIntegrators) {
    for (const Viscous viscous : {Viscous::none, Viscous::artificial, Viscous::laminar}) {
      for (const DensityMethod method : {DensityMethod::summation, DensityMethod::continuity}) {
        testing::State s = testing::lattice_state(1.0, 1.0, 0.04, testing::several_modes, 0.05);
        s.params.time.integrator = integrator;
        s.params.fluid.density = method;
        s.params.time.cfl = 0.1;  // explicit Euler amplifies sound modes: keep it bounded
        set_viscosity(s.params, viscous);
        Simulation sim(s.params, s.particles);
        const Diagnostics start = sim.diagnostics();
        const double scale = momentum_scale(sim.particles());
        for (int k = 0; k < 60; ++k) {
          ASSERT_EQ(sim.step(), StepStatus::ok)
              << to_string(integrator) << ": " << sim.divergence_reason();
        }
        const Diagnostics end = sim.diagnostics();
        EXPECT_LT(std::abs(end.momentum_x - start.momentum_x), 1e-13 * scale)
            << to_string(integrator) << " " << name_of(viscous) << " " << to_string(method);
        EXPECT_LT(std::abs(end.momentum_y - start.momentum_y), 1e-13 * scale)
            << to_string(integrator) << " " << name_of(viscous) << " " << to_string(method);
      }
    }
  }
}

struct EnergyRun {
  double max_drift = 0.0;    ///< max |E(t) - E(0)| / KE(0)
  double dissipated = 0.0;   ///< dissipated / KE(0) at the end
  double min_heating = 0.0;  ///< the smallest heating rate of any step [energy/time]
};

EnergyRun energy_run(EquationOfState eos, DensityMethod method, Viscous viscous, int steps,
                     double background_pressure) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.025, testing::several_modes);
  s.params.fluid.sound_speed = 10.0;
  s.params.fluid.background_pressure = background_pressure;
  s.params.fluid.eos = eos;
  s.params.fluid.gamma = eos == EquationOfState::tait ? 7.0 : 1.0;
  s.params.time.integrator = Integrator::leapfrog;
  s.params.fluid.density = method;
  set_viscosity(s.params, viscous);
  Simulation sim(s.params, s.particles);
  const Diagnostics start = sim.diagnostics();
  EnergyRun run;
  for (int k = 0; k < steps; ++k) {
    if (sim.step() != StepStatus::ok) {  // one failure, not one per remaining step
      ADD_FAILURE() << "diverged: " << sim.divergence_reason();
      run.max_drift = std::numeric_limits<double>::infinity();
      return run;
    }
    const Diagnostics d = sim.diagnostics();
    run.max_drift = std::max(run.max_drift,
                             std::abs(d.total_energy - start.total_energy) / start.kinetic_energy);
    run.dissipated = d.dissipated_energy / start.kinetic_energy;
    run.min_heating =
        k == 0 ? sim.state().heating_rate : std::min(run.min_heating, sim.state().heating_rate);
  }
  return run;
}

struct EnergyCase {
  EquationOfState eos;
  DensityMethod method;
  double background_pressure;
  double bound;          ///< on the inviscid run's max |E(t) - E(0)| / KE(0)
  double viscous_bound;  ///< the same with artificial viscosity
  double laminar_bound;  ///< the same with laminar viscosity
};

// Leapfrog conserves E = KE + U_internal + E_dissipated over 400 steps (t = 0.3, Mach ~ 0.1,
// 40 x 40 particles, cfl 0.25), without viscosity, with the artificial and with the laminar
// one (nu = 0.01, Morris et al. 1997), to a bound per case of 2-3 times its measured drift
// (of KE0): inviscid / artificial / laminar 1.9e-3 / 1.5e-3 / 1.5e-3 (isothermal),
// 6.5e-5 / 1.3e-4 / 1.1e-4 (isothermal with pb = c^2 rho0, whose energy includes
// pb (1/rho - 1/rho0)), 6.5e-5 / 1.3e-4 / 1.1e-4 (Tait), 9.1e-4 / 2.4e-4 / 4.6e-4 (Tait,
// continuity). With viscosity the dissipated term is a real share of the budget (measured
// 0.45-1.2 of KE0, at least 5 times the drift), so the closure is what is tested; the
// laminar heating rate is >= 0 at every step (measured >= 0.12).
// Not covered: continuity density with the isothermal EOS, whose large background
// pressure c^2 rho0 gives a 18% drift at cfl 0.25 that falls as dt^2 (VALIDATION.md).
TEST(Conservation, LeapfrogConservesTotalEnergy) {
  for (const EnergyCase c :
       {EnergyCase{EquationOfState::isothermal, DensityMethod::summation, 0.0, 5e-3, 4e-3, 4e-3},
        EnergyCase{EquationOfState::isothermal, DensityMethod::summation, 100.0, 2e-4, 3e-4, 3e-4},
        EnergyCase{EquationOfState::tait, DensityMethod::summation, 0.0, 2e-4, 3e-4, 3e-4},
        EnergyCase{EquationOfState::tait, DensityMethod::continuity, 0.0, 2e-3, 6e-4, 1.2e-3}}) {
    const std::string label =
        std::string(to_string(c.eos)) + " " + std::string(to_string(c.method));
    const EnergyRun inviscid =
        energy_run(c.eos, c.method, Viscous::none, 400, c.background_pressure);
    EXPECT_LT(inviscid.max_drift, c.bound) << label;
    EXPECT_EQ(inviscid.dissipated, 0.0);
    const EnergyRun viscous =
        energy_run(c.eos, c.method, Viscous::artificial, 400, c.background_pressure);
    EXPECT_LT(viscous.max_drift, c.viscous_bound) << label;
    EXPECT_GT(viscous.dissipated, 0.2) << label;
    EXPECT_LT(viscous.max_drift, 0.2 * viscous.dissipated) << label;
    const EnergyRun laminar =
        energy_run(c.eos, c.method, Viscous::laminar, 400, c.background_pressure);
    EXPECT_LT(laminar.max_drift, c.laminar_bound) << label;
    EXPECT_GT(laminar.dissipated, 0.2) << label;
    EXPECT_GE(laminar.min_heating, 0.0) << label;  // every pair loses energy: K |v_ij|^2 <= 0
    EXPECT_LT(laminar.max_drift, 0.2 * laminar.dissipated) << label;
  }
}

}  // namespace
}  // namespace sph

// run.json's drifts: relative to the initial energy and momentum scale where those are the
// larger, and never a ratio to zero. A fluid at rest (E0 of round-off size, 1.8e-15 for 400
// particles, P = 1e-31) reported 0.12 and 5.8e269 before the 1e-12 M c^2 / M c floor.
TEST(Conservation, RelativeDriftsHaveAnAcousticFloor) {
  sph::Diagnostics initial, now;
  initial.total_energy = 0.25;
  now.total_energy = 0.2475;
  initial.momentum_x = 0.0;
  now.momentum_x = 3e-4;
  now.momentum_y = 4e-4;
  const sph::RelativeDrifts moving = sph::relative_drifts(initial, now, 0.5, 1.0, 10.0);
  EXPECT_NEAR(moving.energy, -0.01, 1e-15);   // (0.2475 - 0.25) / 0.25
  EXPECT_NEAR(moving.momentum, 1e-3, 1e-15);  // 5e-4 / 0.5
  sph::Diagnostics rest0, rest1;
  rest0.total_energy = 1.8319655080683e-15;
  rest1.total_energy = 1.609909082848068e-15;
  rest1.momentum_x = -2.5e-31;
  rest1.momentum_y = 5.2e-31;
  const sph::RelativeDrifts rest = sph::relative_drifts(rest0, rest1, 1e-300, 1.0, 10.0);
  EXPECT_NEAR(rest.energy, -2.2e-16 / 1e-10, 1e-7);  // floor 1e-12 M c^2 = 1e-10
  EXPECT_LT(std::abs(rest.momentum), 1e-18);         // 5.8e-31 / (1e-12 M c = 1e-11)
}

// A fluid driven from rest: lid_driven_cavity.toml at Re = 1000, 200^2, t = 40 (E0 = 1.3e-15 of
// round-off, the lid's work counted in the total, which ends at 3.95e-5 with KE = 0.035). Its
// drift is relative to the kinetic energy it gained (1.13e-3), not to the acoustic floor
// 1e-12 M c^2 = 1e-10 (4e5, which run.json reported before). A fluid that loses its motion
// (KE0 the larger) is measured against KE0, and where |E0| is the largest nothing changes.
TEST(Conservation, RelativeEnergyDriftOfAFluidDrivenFromRestIsAgainstItsKineticEnergy) {
  sph::Diagnostics driven0, driven1;
  driven0.total_energy = 1.3017267423803418e-15;
  driven1.total_energy = 3.951781337335758e-05;
  driven1.kinetic_energy = 0.03500700581541901;
  const sph::RelativeDrifts driven = sph::relative_drifts(driven0, driven1, 0.1, 1.0, 10.0);
  EXPECT_NEAR(driven.energy, (driven1.total_energy - driven0.total_energy) / 0.03500700581541901,
              1e-15);
  sph::Diagnostics decaying0 = driven1, decaying1 = driven0;  // the same run backwards
  decaying0.total_energy = 1e-15;
  decaying1.total_energy = 2e-15 + 1e-6;
  EXPECT_NEAR(sph::relative_drifts(decaying0, decaying1, 0.1, 1.0, 10.0).energy,
              (decaying1.total_energy - decaying0.total_energy) / decaying0.kinetic_energy, 1e-15);
  sph::Diagnostics large0, large1;  // |E0| larger than either kinetic energy: (E - E0) / |E0|
  large0.total_energy = -2.0;
  large0.kinetic_energy = 0.5;
  large1.total_energy = -1.99;
  large1.kinetic_energy = 0.25;
  EXPECT_NEAR(sph::relative_drifts(large0, large1, 0.1, 1.0, 10.0).energy, 0.01 / 2.0, 1e-15);
}

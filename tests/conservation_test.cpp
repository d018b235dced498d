// Conservation of momentum and energy (METHOD.md "Energy: what conserved means here").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core_fixtures.hpp"
#include "sph/conservation.hpp"
#include "sph/diagnostics.hpp"
#include "sph/lattice.hpp"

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

// Every column of measure() (diagnostics.hpp, METHOD.md "Energy") against its definition
// summed here particle by particle: 10,000 particles (three of measure()'s blocks of 4096)
// with unrelated values per field and every 7th a wall, which no column may read. u(rho) is
// (S-15)'s (c^2 / gamma) ln(rho / rho0), written out here; the gravity potential -m g . r.
// Tolerance 1e-12 of each sum's own scale (sum of |terms|): the two sides add the same
// 8,571 terms in different orders, a few ulp per term at most.
TEST(Diagnostics, EveryColumnIsItsSumOverTheFluidParticles) {
  const std::size_t n = 10000;
  Particles p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    p.x[i] = 0.5 + 0.4 * std::sin(1.3 * t);
    p.y[i] = 0.5 + 0.4 * std::cos(0.7 * t + 0.2);
    p.vx[i] = 0.3 * std::sin(0.37 * t) + 0.1;  // P_x and P_y of different signs and sizes
    p.vy[i] = -0.8 * std::cos(0.91 * t) - 0.4;
    p.mass[i] = 1e-4 * (1.0 + 0.5 * std::sin(2.1 * t));
    p.density[i] = 1.0 + 0.05 * std::sin(0.23 * t) + 0.01 * std::cos(5.0 * t);
    p.kind[i] = i % 7 == 3 ? ParticleKind::wall : ParticleKind::fluid;
    if (p.kind[i] == ParticleKind::wall) {  // values no column may see
      p.vx[i] = p.vy[i] = 50.0;
      p.density[i] = 7.0;
    }
  }
  FluidParams fluid;
  fluid.sound_speed = 3.0;
  fluid.gamma = 1.5;
  fluid.gravity_x = 0.7;
  fluid.gravity_y = -2.0;
  Diagnostics d;
  d.dissipated_energy = 0.125;
  d.wall_energy = 0.0625;
  measure(p, fluid, d, 2);
  double ke = 0, ie = 0, px = 0, py = 0, grav = 0, rho_sum = 0, count = 0;
  double ke_scale = 0, ie_scale = 0, px_scale = 0, py_scale = 0, grav_scale = 0;
  double rho_min = 1e300, rho_max = -1e300, fastest = 0;
  const double c2_over_gamma = fluid.sound_speed * fluid.sound_speed / fluid.gamma;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    const double m = p.mass[i], speed = std::hypot(p.vx[i], p.vy[i]);
    const double u = c2_over_gamma * std::log(p.density[i] / fluid.rest_density);
    const double phi = -(fluid.gravity_x * p.x[i] + fluid.gravity_y * p.y[i]);
    ke += 0.5 * m * speed * speed;
    ie += m * u;
    px += m * p.vx[i];
    py += m * p.vy[i];
    grav += m * phi;
    ke_scale += 0.5 * m * speed * speed;
    ie_scale += std::abs(m * u);
    px_scale += std::abs(m * p.vx[i]);
    py_scale += std::abs(m * p.vy[i]);
    grav_scale += std::abs(m * phi);
    rho_sum += p.density[i];
    rho_min = std::min(rho_min, p.density[i]);
    rho_max = std::max(rho_max, p.density[i]);
    fastest = std::max(fastest, speed);
    ++count;
  }
  const double tol = 1e-12;
  EXPECT_NEAR(d.kinetic_energy, ke, tol * ke_scale);
  EXPECT_NEAR(d.internal_energy, ie, tol * ie_scale);
  EXPECT_NEAR(d.momentum_x, px, tol * px_scale);
  EXPECT_NEAR(d.momentum_y, py, tol * py_scale);
  EXPECT_NEAR(d.gravity_energy, grav, tol * grav_scale);
  EXPECT_NEAR(d.total_energy, ke + ie + 0.125 + 0.0625 + grav,
              tol * (ke_scale + ie_scale + grav_scale + 1.0));
  EXPECT_EQ(d.density_min, rho_min);  // a min and a max are exact in any order
  EXPECT_EQ(d.density_max, rho_max);
  EXPECT_NEAR(d.density_mean, rho_sum / count, tol * rho_max);
  EXPECT_NEAR(d.max_speed, fastest, tol * fastest);  // the root of the largest square
  // The columns are not trivially alike: P_x and P_y differ in sign (a swapped sum shows).
  ASSERT_GT(px, 0.01 * px_scale);
  ASSERT_LT(py, -0.01 * py_scale);
}

// A column of fluid falling freely (a block at rest in a closed box without walls, g along
// -y; Tait's EOS, whose tension at the free surface holds the block together): the pair
// forces are antisymmetric, so the only impulse is gravity's, P_y(t) = -M g t and P_x = 0,
// and the centre of mass falls as y0 - g t^2 / 2 (leapfrog integrates a constant force
// exactly), so the gravity energy M g y_cm drops by M g^2 t^2 / 2 (METHOD.md "Momentum",
// "Energy"). 40 steps to t = 0.02, the block's fall (2e-4) far from the box's floor.
// Tolerances: 1e-12 of M g t for the momenta (the pair forces cancel to round-off: 1e-13 of
// sum m |v| in MomentumToRoundOffForEveryIntegrator) and 1e-9 of the energy's change (a
// difference of two sums of size M g y_cm, 1e3 times larger, each exact to a few ulp).
TEST(Diagnostics, FreeFallMomentumIsTheImpulseOfGravity) {
  SimulationParams params;
  params.domain = Domain{1.0, 1.0, false, false};
  params.fluid.eos = EquationOfState::tait;
  params.fluid.gamma = 7.0;
  params.fluid.sound_speed = 1.0;
  params.divergence.max_density_deviation = 0.9;  // the block's corners sum to ~0.3 rho0
  const double g = 1.0;
  params.fluid.gravity_y = -g;
  params.time.t_end = 0.02;
  LatticeParams lp;
  lp.spacing = 0.04;
  lp.h_over_dx = 1.3;
  Particles particles = build_lattice(
      params, lp, [](double x, double y) { return x > 0.3 && x < 0.7 && y > 0.3 && y < 0.7; },
      testing::at_rest);
  params.time.cfl = 0.02 / 40 * params.fluid.sound_speed / params.smoothing_length;
  Simulation sim(params, particles);
  double mass = 0.0, y_cm = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    mass += particles.mass[i];
    y_cm += particles.mass[i] * particles.y[i];
  }
  y_cm /= mass;
  const Diagnostics start = sim.diagnostics();
  EXPECT_NEAR(start.gravity_energy, mass * g * y_cm, 1e-12 * mass * g);
  ASSERT_TRUE(testing::run_to_end(sim)) << sim.divergence_reason();
  EXPECT_EQ(sim.step_count(), 40);
  const Diagnostics end = sim.diagnostics();
  const double t = sim.time();
  EXPECT_NEAR(end.momentum_y, -mass * g * t, 1e-12 * mass * g * t);
  EXPECT_NEAR(end.momentum_x, 0.0, 1e-12 * mass * g * t);
  const double fall = 0.5 * mass * g * g * t * t;
  EXPECT_NEAR(end.gravity_energy - start.gravity_energy, -fall, 1e-9 * fall);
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

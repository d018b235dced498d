#pragma once
/// \file simulation.hpp
/// The SPH state and its time stepping: the one object the command line, the renderer and
/// the tests drive. Knows nothing of files, scenes or OpenGL.

#include <cstdint>
#include <memory>
#include <string>

#include "config.hpp"
#include "diagnostics.hpp"
#include "particles.hpp"

namespace sph {

enum class StepStatus { ok, diverged };

/// Which optional physics terms a run uses (for run.json); the pressure term is always on.
struct ActiveTerms {
  bool artificial_viscosity = false;
  bool laminar_viscosity = false;
  bool continuity_density = false;
  bool adaptive_time_step = false;
  bool walls = false;
  bool gravity = false;
  bool particle_shifting = false;
};

/// Everything a Simulation carries from one step to the next: restoring it continues the run
/// bit for bit. The particle arrays are in memory order (the fluid in the cell order of the
/// last evaluation, then the walls), and ax, ay, density_rate are the last
/// evaluation's, the integrators' history (leapfrog's a(n), continuity's d rho/dt).
/// Whatever the core adds to its step-to-step state belongs here too.
struct SimulationState {
  Particles particles;
  double time = 0.0;                       ///< [time]
  std::int64_t steps = 0;                  ///< steps taken
  double last_dt = 0.0;                    ///< the last step's dt [time]
  double dissipated_energy = 0.0;          ///< accumulated heating (Diagnostics) [energy]
  double heating_rate = 0.0;               ///< dE_visc/dt at the current state [energy/time]
  std::int64_t force_evaluations = 0;      ///< evaluations so far
  std::int64_t last_force_violations = 0;  ///< particles over the force bound in the last step
  std::int64_t steps_with_violations = 0;  ///< steps with at least one violation
};

class Simulation {
 public:
  /// Takes the initial particles (positions, velocities, masses); computes the first
  /// density, pressure and acceleration. Throws std::invalid_argument on parameters the
  /// core cannot run (h <= 0, a box narrower than 3 cells of size 2h, ...).
  Simulation(const SimulationParams& params, Particles particles);
  /// Continues from a state exported by state() under the same params: no evaluation is
  /// run, so the next step() is the one the exporting run would have taken. Throws
  /// std::invalid_argument on params the core cannot run or an inconsistent state (array
  /// sizes, ids that are not a permutation, non-finite values, negative counters).
  Simulation(const SimulationParams& params, SimulationState state);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances one step of the configured integrator. On StepStatus::diverged the state is
  /// the one that failed and divergence_reason() says why.
  StepStatus step();

  const Particles& particles() const;
  const SimulationParams& params() const;
  double time() const;
  std::int64_t step_count() const;
  double last_dt() const;
  /// The dt the next step will take (fixed Courant step, or the adaptive one).
  double next_dt() const;
  /// Accumulated artificial-viscosity heating [energy].
  double dissipated_energy() const;
  /// Force evaluations so far (the work measure of the work-precision charts).
  std::int64_t force_evaluations() const;
  /// Particles that violated the force bound (S-25) in the last step.
  std::int64_t last_force_violations() const;
  /// Steps with at least one violation, so far.
  std::int64_t steps_with_violations() const;
  const std::string& divergence_reason() const;
  /// The threads the run uses: SimulationParams::threads, at most one per
  /// SimulationParams::min_particles_per_thread particles.
  int threads() const;
  /// Runs the following steps on min(n, threads()) threads, at least 1 (n <= 0: threads()),
  /// until called again. The results are bit-identical for any count (determinism_test), so
  /// a caller may lend cores to other work for a while (sph-render does while it draws a
  /// frame).
  void set_active_threads(int n);
  /// The threads the next step runs on.
  int active_threads() const;
  ActiveTerms active_terms() const;
  /// The current diagnostics row.
  Diagnostics diagnostics() const;
  /// The full step-to-step state (a copy), for checkpoints.
  SimulationState state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sph

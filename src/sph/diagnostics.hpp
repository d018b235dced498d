#pragma once
/// \file diagnostics.hpp
/// Conserved quantities and field statistics of a state, METHOD.md "Energy".

#include <cstdint>

#include "config.hpp"
#include "particles.hpp"

namespace sph {

/// One row of diagnostics.csv.
struct Diagnostics {
  std::int64_t step = 0;
  double time = 0.0;             ///< [time]
  double dt = 0.0;               ///< the step just taken (0 before the first) [time]
  double kinetic_energy = 0.0;   ///< sum m |v|^2 / 2
  double internal_energy = 0.0;  ///< sum m u(rho), u from the EOS, u(rho0) = 0
  /// Accumulated heating: of the artificial and laminar viscosity and the density diffusion,
  /// less the work of generalised walls and of a body force along a periodic axis on the
  /// fluid (neither has a potential; docs/NUMERICS.md "Generalised walls").
  double dissipated_energy = 0.0;
  double total_energy = 0.0;  ///< kinetic + internal + dissipated + wall + gravity
  double momentum_x = 0.0;    ///< sum m vx
  double momentum_y = 0.0;    ///< sum m vy
  double density_min = 0.0;
  double density_max = 0.0;
  double density_mean = 0.0;
  double max_speed = 0.0;
  std::int64_t dt_force_violations = 0;  ///< particles violating the force bound this step
  /// sum_i m_i sum_w phi(r_iw), the potential of the wall force (S-22), WallForceLaw; the
  /// caller of measure() sets it (it needs the wall particles' grid).
  double wall_energy = 0.0;
  double gravity_energy = 0.0;  ///< -sum_i m_i g . r_i, zero at the origin
};

/// Fills the energy, momentum and field columns from the fluid particles. Deterministic:
/// sums over fixed blocks of particles in memory order, then over the blocks in order, so
/// the result does not depend on `threads` (OpenMP threads; 0 = the OpenMP default). Reads
/// `out.dissipated_energy` and `out.wall_energy` for the total.
void measure(const Particles& particles, const FluidParams& fluid, Diagnostics& out,
             int threads = 1);

}  // namespace sph

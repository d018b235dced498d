#pragma once
/// \file conservation.hpp
/// Which conservation laws a run's configuration keeps, and why not where it does not:
/// the drift run.json reports is an error only for a quantity that is conserved.

#include <string>

#include "sph/config.hpp"
#include "sph/diagnostics.hpp"
#include "sph/simulation.hpp"

namespace sph {

/// Whether the fluid's total momentum is conserved, and the one-line reason where not.
struct MomentumBudget {
  bool conserved = true;
  std::string note;  ///< "" when conserved; else "not conserved: <why>; the drift is ..."
};

/// METHOD.md "Energy": only the antisymmetric pair forces conserve momentum. Walls and
/// gravity exchange momentum with the fluid, and particle shifting's velocity correction
/// changes each velocity on its own. `terms` are the run's (Simulation::active_terms()).
MomentumBudget momentum_budget(const ActiveTerms& terms, const SimulationParams& params);

/// The drifts run.json reports, each relative to its scale.
struct RelativeDrifts {
  double energy = 0.0;    ///< (E - E0) / max(|E0|, KE0, KE, 1e-12 M c^2)
  double momentum = 0.0;  ///< |P - P0| / max(momentum_scale, 1e-12 M c)
};

/// Drifts of the total energy and momentum from `initial` to `now`. `momentum_scale` is the
/// sum of m |v| the momentum drift is measured against [momentum]; `fluid_mass` M [mass] and
/// `sound_speed` c [length/time] set the floor of both scales: changes below 1e-12 of the
/// acoustic scales M c^2 and M c are round-off, so a fluid at rest (E0 = 0, P = 0) reports
/// drifts of round-off size, not their ratio to zero. The energy's scale is also at least
/// the kinetic energy at either end, so a fluid driven from rest (E0 = 0, the driving work
/// counted in the total) reports its drift relative to the motion it gained.
RelativeDrifts relative_drifts(const Diagnostics& initial, const Diagnostics& now,
                               double momentum_scale, double fluid_mass, double sound_speed);

}  // namespace sph

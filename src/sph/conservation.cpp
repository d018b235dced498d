#include "sph/conservation.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

MomentumBudget momentum_budget(const ActiveTerms& terms, const SimulationParams& params) {
  MomentumBudget budget;
  if (terms.walls || terms.gravity) {
    budget.conserved = false;
    budget.note = std::string("not conserved: ") +
                  (terms.walls && terms.gravity ? "walls and gravity"
                   : terms.walls                ? "walls"
                                                : "gravity") +
                  " exchange momentum with the fluid; the drift is their impulse";
  } else if (terms.particle_shifting && params.shifting.correct_velocity) {
    // The Taylor correction (shifting.hpp) changes each velocity on its own, not in pairs.
    budget.conserved = false;
    budget.note =
        "not conserved: particle shifting's velocity correction (dr . grad) v is not "
        "antisymmetric in pairs; the drift is its truncation error";
  }
  return budget;
}

RelativeDrifts relative_drifts(const Diagnostics& initial, const Diagnostics& now,
                               double momentum_scale, double fluid_mass, double sound_speed) {
  constexpr double kRoundOff = 1e-12;
  const double energy_floor = kRoundOff * fluid_mass * sound_speed * sound_speed;
  const double momentum_floor = kRoundOff * fluid_mass * sound_speed;
  RelativeDrifts drifts;
  // A fluid driven from rest (a lid, a body force) starts with E0 of round-off size and
  // gains its kinetic energy from work that the total counts: the scale is then the kinetic
  // energy, the larger of the initial and the present one.
  drifts.energy = (now.total_energy - initial.total_energy) /
                  std::max({std::abs(initial.total_energy), initial.kinetic_energy,
                            now.kinetic_energy, energy_floor, 1e-300});
  drifts.momentum =
      std::hypot(now.momentum_x - initial.momentum_x, now.momentum_y - initial.momentum_y) /
      std::max({momentum_scale, momentum_floor, 1e-300});
  return drifts;
}

}  // namespace sph

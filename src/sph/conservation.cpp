#include "sph/conservation.hpp"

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

}  // namespace sph

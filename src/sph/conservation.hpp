#pragma once
/// \file conservation.hpp
/// Which conservation laws a run's configuration keeps, and why not where it does not:
/// the drift run.json reports is an error only for a quantity that is conserved.

#include <string>

#include "sph/config.hpp"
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

}  // namespace sph

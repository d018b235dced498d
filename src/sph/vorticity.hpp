#pragma once
/// \file vorticity.hpp
/// The SPH estimates of the vorticity omega = dv/dx - du/dy (the z component of curl v) and
/// of the divergence du/dx + dv/dy at every particle, for pictures and diagnostics; the
/// equations of motion use neither.

#include <vector>

#include "config.hpp"
#include "particles.hpp"

namespace sph {

/// omega_i = sum_j (m_j / rho_j) ((v_i - v_j) x grad_i W_ij)_z over the fluid neighbours j
/// within 2h (minimum image along periodic axes) [1/time]: Monaghan (1992) section 2.3,
/// "(curl v)_i = (1/rho_i) sum_j m_j v_ij x grad_i W_ij", written with the volumes m_j/rho_j
/// (Monaghan 2005, section 4) so that a uniform rotation v = Omega (-y, x) gives 2 Omega in
/// the bulk of a lattice. Wall particles (ParticleKind::wall) are neither summed over nor
/// given a value (0). Near a free surface the kernel's support is cut and the estimate is
/// low, as every SPH gradient there is. Needs x, y, vx, vy, mass and density of equal size;
/// O(N) with a neighbour grid of cells 2h wide.
std::vector<double> vorticity(const Particles& particles, const Domain& domain,
                              double smoothing_length);

/// (div v)_i = -sum_j (m_j / rho_j) v_ij . grad_i W_ij over the same neighbours (Monaghan
/// 1992 section 2.3), so that v = (x, y) gives 2 in the bulk [1/time]. Walls get 0.
std::vector<double> divergence(const Particles& particles, const Domain& domain,
                               double smoothing_length);

}  // namespace sph

#pragma once
/// \file lattice.hpp
/// Initial particle layout: a square or hexagonal lattice that tiles the periodic box,
/// restricted to a fill region, optionally jittered, with mass set so that the unjittered
/// lattice sums to rho0 exactly under (S-11).

#include <array>
#include <functional>

#include "config.hpp"
#include "particles.hpp"

namespace sph {

/// Region test: true where the box is filled with fluid. (x, y) in [0,width) x [0,height).
using FillFunction = std::function<bool(double x, double y)>;
/// Initial velocity field (u, v) at (x, y).
using VelocityFunction = std::function<std::array<double, 2>(double x, double y)>;

/// The lattice actually laid in the box: counts and the spacings after adjustment.
struct LatticeLayout {
  int columns = 0;        ///< lattice sites along x
  int rows = 0;           ///< lattice sites along y (even for hex, so the pattern tiles)
  double step_x = 0.0;    ///< distance between columns [length] (= width / columns)
  double step_y = 0.0;    ///< distance between rows [length] (= height / rows)
  double offset_x = 0.0;  ///< shift of odd rows along x (step_x / 2 for hex, 0 for square)
  double spacing = 0.0;   ///< effective dx used for h = h_over_dx * dx [length]
};

/// The layout that tiles `domain` with spacing close to `params.spacing`.
/// Throws std::invalid_argument on a spacing <= 0 or a box that holds fewer than 2 sites.
LatticeLayout lattice_layout(const Domain& domain, const LatticeParams& params);

/// Particle mass m with sum_j m W(r_ij, h) = rho0 at every site of the infinite lattice,
/// W the kernel of `kind`.
double lattice_mass(const LatticeLayout& layout, double smoothing_length, double rest_density,
                    KernelKind kind = KernelKind::cubic_spline);

/// Lays the particles: sites where `fill` holds, displaced by the seeded jitter (wrapped
/// into the box), with velocity `velocity` at the displaced position. Along a periodic axis
/// the sites are at (i + 1/2) step, i = 0 .. n - 1; along a closed one at i step,
/// i = 1 .. n - 1 (one step from each edge, where repulsive walls go), or, with generalised
/// walls (WallModel::generalised), at (i + 1/2) step as well (half a step from the wall's
/// face, the edge, with the wall's own sites beyond it). Sets
/// `sim.smoothing_length` from the layout. Density and pressure are left for the
/// simulation to compute.
Particles build_lattice(SimulationParams& sim, const LatticeParams& params,
                        const FillFunction& fill, const VelocityFunction& velocity);

}  // namespace sph

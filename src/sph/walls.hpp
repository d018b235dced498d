#pragma once
/// \file walls.hpp
/// Fixed wall particles (ParticleKind::wall) and their repulsive force, (S-22) in the form
/// of Monaghan (1994): where they are laid (the edges of a closed box, straight segments,
/// the outline of a region), which lattice sites they leave to the fluid, and the force law
/// and its potential, shared by the force sweep, the diagnostics and the tests.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config.hpp"
#include "lattice.hpp"
#include "neighbor_grid.hpp"
#include "particles.hpp"

namespace sph {

/// The wall particles as the fluid's neighbours (ForceEvaluator::wall_neighbours()), for a
/// pass other than the force evaluation (particle shifting): particles in the cell order of
/// `grid`, a grid of the fluid grid's geometry (same domain and cell side), and per
/// cell of it whether any wall particle lies in its stencil. Velocities are those the
/// fluid's gradients see: the ghost velocity v~_w of no-slip walls (Adami et al. 2012 eq.
/// 22-23), the wall's own elsewhere. Volumes m_w / rho_w.
struct WallNeighbours {
  const NeighborGrid* grid = nullptr;
  const double* x = nullptr;
  const double* y = nullptr;
  const double* vx = nullptr;
  const double* vy = nullptr;
  const double* volume = nullptr;
  const std::uint8_t* near = nullptr;
};

/// The Lennard-Jones-like wall force of (S-22), Monaghan (1994), per unit mass:
///     a(r) = D [ (r0/r)^p1 - (r0/r)^p2 ] r_vec / r^2     for r < r0, 0 beyond,
/// r_vec from the wall particle to the fluid particle, so a > 0 pushes away from the wall
/// for r < r0 (p1 > p2). Its potential, a = -grad phi, continuous with phi(r0) = 0:
///     phi(r) = D [ (r0/r)^p1 / p1 - (r0/r)^p2 / p2 ] - D [ 1/p1 - 1/p2 ].
class WallForceLaw {
 public:
  explicit WallForceLaw(const WallParams& p)
      : strength_(p.strength),
        cutoff2_(p.cutoff * p.cutoff),
        half_p1_(0.5 * p.exponent_1),
        half_p2_(0.5 * p.exponent_2),
        inv_p1_(1.0 / p.exponent_1),
        inv_p2_(1.0 / p.exponent_2) {}

  double cutoff_squared() const { return cutoff2_; }

  /// The factor A of a = A r_vec at squared distance r2 (0 for r2 >= r0^2) [1/time^2].
  double acceleration_factor(double r2) const {
    if (!(r2 < cutoff2_)) return 0.0;
    const double s2 = cutoff2_ / r2;  // (r0/r)^2
    return strength_ * (std::pow(s2, half_p1_) - std::pow(s2, half_p2_)) / r2;
  }

  /// phi at squared distance r2 (0 for r2 >= r0^2) [length^2/time^2].
  double potential(double r2) const {
    if (!(r2 < cutoff2_)) return 0.0;
    const double s2 = cutoff2_ / r2;
    return strength_ * (std::pow(s2, half_p1_) * inv_p1_ - std::pow(s2, half_p2_) * inv_p2_ -
                        (inv_p1_ - inv_p2_));
  }

  /// Both at once (the sweep needs both; the powers are shared).
  void evaluate(double r2, double& factor, double& potential) const {
    if (!(r2 < cutoff2_)) {
      factor = potential = 0.0;
      return;
    }
    const double s2 = cutoff2_ / r2;
    const double s_p1 = std::pow(s2, half_p1_), s_p2 = std::pow(s2, half_p2_);
    factor = strength_ * (s_p1 - s_p2) / r2;
    potential = strength_ * (s_p1 * inv_p1_ - s_p2 * inv_p2_ - (inv_p1_ - inv_p2_));
  }

  /// phi''(r0) = (p1 - p2) D / r0^2: the squared angular frequency of a fluid particle
  /// oscillating about r0 in one wall particle's field (the wall time-step bound).
  static double stiffness_at_cutoff(const WallParams& p) {
    return (p.exponent_1 - p.exponent_2) * p.strength / (p.cutoff * p.cutoff);
  }

 private:
  double strength_;
  double cutoff2_;
  double half_p1_, half_p2_;
  double inv_p1_, inv_p2_;
};

using WallPoint = std::array<double, 2>;

/// The wall particles of `layout`: along each requested box edge at the midpoints of
/// round(L / spacing) equal intervals (so they tile a periodic direction, and a fluid
/// lattice column sits between two of them when the spacing divides dx: walls.cpp says
/// why), along each segment every ~spacing from end to end, and, where `region` is set, at the
/// outline of the region: the sites of a square lattice of that spacing inside the region
/// with a 4-neighbour outside it. Coordinates along periodic axes are wrapped; points closer
/// than spacing / 1000 to an earlier one are dropped (shared corners). Deterministic order.
/// Throws std::invalid_argument for a side on a periodic axis, a non-positive spacing, or a
/// point outside the box along a closed axis.
std::vector<WallPoint> wall_points(const Domain& domain, const WallLayout& layout,
                                   const FillFunction& region = {});

/// The particles of generalised walls (WallModel::generalised): the sites of the fluid's
/// square lattice `lattice` (at (i + 1/2) step along every axis, like the fluid's own sites
/// with these walls) continued outside the box beyond each requested closed edge, `layers`
/// rows (or columns) deep, corner blocks where both edges of a corner have walls. Each particle
/// then stands for the same volume as a fluid one, and the fluid's outermost sites lie step / 2
/// from the wall's face, the box's edge. Deterministic order. Throws std::invalid_argument for a
/// side on a periodic axis, a segment or a region (the generalised walls are the box's edges only),
/// or fewer than one layer.
std::vector<WallPoint> generalised_wall_points(const Domain& domain, const WallLayout& layout,
                                               const LatticeLayout& lattice, int layers);

/// The edge a generalised wall particle at (x, y) lies beyond: bottom or top where y is
/// outside [0, height] (so those walls span the corners, like a lid), else left or right;
/// for a point inside the box, the nearest closed edge.
WallSide wall_side(const Domain& domain, double x, double y);

/// The prescribed velocity of a generalised wall particle at (x, y): its side's tangential
/// speed (WallParams::side_speed) along the side.
std::array<double, 2> wall_velocity(const Domain& domain, const WallParams& walls, double x,
                                    double y);

/// The fluid's fill restricted to sites that are outside `region` (if set) and farther than
/// `cutoff` (r0) from every wall point, so that no fluid particle starts inside the wall's
/// repulsion. O(1) per query (a cell grid of the wall points).
FillFunction clear_of_walls(FillFunction fill, const Domain& domain,
                            const std::vector<WallPoint>& walls, double cutoff,
                            const FillFunction& region = {});

/// Appends the wall particles: kind wall, at rest, mass `mass` (used only with
/// WallParams::in_density), density rho0, ids continuing after the last one.
void append_walls(Particles& particles, const std::vector<WallPoint>& walls, double mass,
                  double rest_density);

}  // namespace sph

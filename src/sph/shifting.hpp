#pragma once
/// \file shifting.hpp
/// Particle shifting (docs/NUMERICS.md "Particle shifting"): after each step's position
/// update, every fluid particle moves by a small displacement down the gradient of the
/// particle concentration, which keeps the arrangement regular where the flow stretches it
/// (the stagnation points of the Taylor-Green vortex), and its velocity is corrected by the
/// first-order Taylor expansion of the velocity field to the new position.
///
///   dr_i = -D sum_j V_j [1 + R (W_ij / W(dx_i))^n] grad_i W_ij          (shift)
///   D    = A h U dt,  U = max_i |v_i|                                 (diffusion coefficient)
///   |dr_i| <= max_shift h                                            (cap)
///   v_i <- v_i + (dr_i . grad) v_i,
///   grad v_i = [sum_j V_j (v_j - v_i) (x) grad_i W_ij] L_i,
///   L_i = [sum_j V_j (r_j - r_i) (x) grad_i W_ij]^-1                   (Taylor correction)
///
/// with V_j = m_j / rho_j and dx_i = sqrt(m_i / rho0). The shift is Sun et al. (2017) eq. 7,
/// dr = -CFL Ma (2h)^2 sum_j [...], whose CFL Ma = U dt / h makes A = 4 (and their R = 0.2,
/// n = 4; the anti-clumping term after Monaghan (2000)); it is the Fickian
/// shift dr = -D grad C of Lind et al. (2012) with a global speed. The velocity correction
/// is the Taylor-series correction of Lind et al. (2012), with the renormalised gradient of
/// Randles & Libersky (1996). Citations in docs/NUMERICS.md "Particle shifting".
///
/// The particles must be in the grid's cell order (Simulation sorts its arrays by cell at
/// every evaluation; the shift runs after that sort). The pair loop is a pair sweep
/// (sweeps::shift_pairs, pair_sweeps.hpp: blocks of four neighbours, the same bits in the
/// baseline and AVX2 copies) that visits each pair once over the forward stencil in the
/// grid's row groups, as the force sweep, so the result is the same for any thread count.
/// Nothing is carried from step to step.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "config.hpp"
#include "neighbor_grid.hpp"
#include "pair_sweeps.hpp"
#include "particles.hpp"
#include "walls.hpp"

namespace sph {

class ParticleShifter {
 public:
  /// `isa`: the pair sweep's copy (the same bits in each; tests choose one).
  ParticleShifter(const ShiftingParams& params, double smoothing_length, double rest_density,
                  int threads, sweeps::Isa isa = sweeps::best_isa());

  /// Shifts the first `fluid` particles of `particles` (positions inside the box, `grid`
  /// built on them and the arrays sorted into its cell order, so that cell c holds the
  /// indices [cell_start()[c], cell_start()[c+1])) for a step of `dt`: moves x, y by dr_i, and adds
  /// (dr_i . grad) v_i, the gradient taken from (vx, vy), to (vx, vy) and, when given (non-null),
  /// to the second velocity field (extra_vx, extra_vy) of an integrator stage (leapfrog's
  /// v(n+1/2)). Densities are read as they are (the last evaluation's). Wall particles in
  /// `particles` (after the first `fluid`) are not read: walls enter the sums through
  /// `walls` only, and never move. Positions may leave the box by up to max_shift h:
  /// the caller wraps them. Throws std::invalid_argument when the grid does not hold exactly
  /// the `fluid` particles.
  ///
  /// With `summation`, it also adds the unnormalised (S-11) sums sum_j m_j f(q_ij) of
  /// `kernel`'s shape at the positions before the shift to summation->sum, the bits of
  /// sweeps::density_pairs with uniform false: inside its own pair sweep
  /// (ShiftPairs::summation), or by density_pairs where every particle is at rest and no
  /// shift sweep runs.
  struct Summation {
    KernelKind kernel;
    double* sum;
  };
  ///
  /// With `walls` (generalised walls, walls.hpp), the wall particles enter the sums as
  /// neighbours that do not move: their volumes in the concentration gradient, so that a
  /// wall that fills the kernel's support leaves the concentration even and pushes no
  /// particle out (as the background pressure of Adami et al.'s 2013 transport velocity sees
  /// the walls), and their ghost velocities in the velocity gradient of the Taylor
  /// correction, which sees the no-slip wall as the viscous term does.
  void apply(Particles& particles, std::size_t fluid, const NeighborGrid& grid, double dt,
             double* extra_vx = nullptr, double* extra_vy = nullptr,
             const Summation* summation = nullptr, const WallNeighbours* walls = nullptr);

  /// The OpenMP threads of the following apply() calls (the same bits for any count).
  void set_threads(int threads) { threads_ = threads; }

  /// The displacement of the last apply(), by particle index [length].
  const std::vector<double>& shift_x() const { return shift_x_; }
  const std::vector<double>& shift_y() const { return shift_y_; }

 private:
  /// From the pair sums: the shifts (into shift_x_, shift_y_) and the velocity corrections
  /// of the first n particles, added to their positions and velocities (and the corrections
  /// to extra_vx/vy where given).
  void apply_shifts(Particles& particles, std::int64_t n, double diffusion, double* extra_vx,
                    double* extra_vy);
  /// The wall particles' terms of the pair loop's sums, added to those of the fluid
  /// particles of `grid` in cells near a wall (apply()'s `walls`).
  void add_wall_sums(const Particles& particles, const NeighborGrid& grid,
                     const WallNeighbours& walls);
  /// The pair loop's sums, pointers into sums_.
  sweeps::ShiftSums sum_arrays();

  ShiftingParams params_;
  double smoothing_length_;
  double rest_density_;
  int threads_;
  sweeps::Isa isa_;
  std::vector<double> shift_x_, shift_y_;
  std::vector<double> volume_;             ///< V = m / rho, the pair loop's input
  std::vector<double> inverse_reference_;  ///< 1 / f(dx / h), the pair loop's input
  /// The pair loop's sums (sweeps::ShiftSums), by particle: the concentration gradient (x,
  /// y), B (xx, xy, yy) and U (xx, xy, yx, yy).
  std::array<std::vector<double>, 9> sums_;
};

}  // namespace sph

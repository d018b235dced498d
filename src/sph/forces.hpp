#pragma once
/// \file forces.hpp
/// One SPH force evaluation: the density sweep and the force sweep.
///
/// The sweeps work on the particle arrays in the grid's cell order (the caller sorts them:
/// Simulation sorts at every evaluation), so every stencil segment is one contiguous,
/// branch-free loop the compiler vectorises. Each pair is visited once (a forward half
/// stencil) and adds to both particles, as Newton's third law allows; rows of cells whose
/// forward stencils write disjoint rows run on different threads, and the groups of such
/// rows one after another (NeighborGrid::row_groups), so that every particle receives the
/// same additions in the same order for any number of threads: the result is bit-identical.
///
/// Walls and gravity (METHOD.md "Momentum": + (1/m_i) sum_walls F_ij + g) are a separate
/// pass after the fluid sweep, so the fluid pair loop stays branch-free: the fixed wall
/// particles sit in a second grid with the fluid grid's cells, so each fluid particle
/// gathers the wall particles of its own stencil. Both are off unless the scene has walls
/// or a non-zero gravity.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "config.hpp"
#include "eos.hpp"
#include "kernel.hpp"
#include "neighbor_grid.hpp"
#include "particles.hpp"
#include "walls.hpp"

namespace sph {

/// What a force evaluation needs besides the particles and the grid.
struct ForceModel {
  Domain domain;
  Kernel kernel;  ///< the spline or a Wendland kernel (particles.kernel)
  EquationOfStateModel eos;
  ViscosityParams viscosity;
  double sound_speed;  ///< c in Pi_ij (S-20)
  DensityMethod density_method;
  int threads;             ///< 0 = OpenMP default
  WallParams walls = {};   ///< the wall force (S-22), used once set_walls() gave wall particles
  double gravity_x = 0.0;  ///< body force per unit mass g [length/time^2]; 0 = off
  double gravity_y = 0.0;
  /// Density diffusion (continuity density only), off unless set; rho0 for its
  /// hydrostatic form (Fourtakas et al. 2019).
  DiffusionParams diffusion = {};
  double rest_density = 1.0;
};

/// The force model of a run's parameters, `threads` OpenMP threads (0 = the default).
inline ForceModel force_model(const SimulationParams& p, int threads) {
  return ForceModel{p.domain,
                    Kernel(p.kernel, p.smoothing_length),
                    EquationOfStateModel(p.fluid),
                    p.fluid.viscosity,
                    p.fluid.sound_speed,
                    p.fluid.density,
                    threads,
                    p.walls,
                    p.fluid.gravity_x,
                    p.fluid.gravity_y,
                    p.fluid.diffusion,
                    p.fluid.rest_density};
}

class ForceEvaluator {
 public:
  explicit ForceEvaluator(const ForceModel& model) : model_(model) {}

  /// The whole evaluation for `grid`, built on the fluid particles' current positions with
  /// those particles, [0, grid.cell_start().back()), then sorted into its cell order (cell
  /// c holds indices cell_start()[c] .. cell_start()[c+1]); later particles (walls) are
  /// not touched. Density by (S-11) (summation) or pressure from the integrated density
  /// (continuity), then accelerations and, for continuity, d rho/dt. Returns the heating
  /// rate: of artificial viscosity dE/dt = (1/2) sum_i sum_j m_i m_j Pi_ij v_ij . grad_i W_ij
  /// (>= 0), of laminar viscosity -(1/2) sum_i sum_j m_i m_j K_ij |v_ij|^2 (>= 0, K_ij of
  /// sweeps::ForcePairs::kinematic_viscosity), and with density diffusion minus the rate sum_i m_i
  /// (du/drho)_i D_i at which the diffusion changes the internal energy (so total_energy counts it
  /// as dissipated).
  double evaluate(Particles& particles, const NeighborGrid& grid);

  /// Whether evaluate() reads the velocities (viscosity, continuity density).
  bool reads_velocity() const {
    return model_.viscosity.active() || model_.density_method == DensityMethod::continuity;
  }

  /// Fixes the wall particles (positions inside the box, masses) for every later evaluation;
  /// n = 0 means no walls. They are kept in the cell order of a grid built like the fluid
  /// grid (same domain and support radius), whose stencils evaluate() reuses.
  void set_walls(const double* x, const double* y, const double* mass, std::size_t n);
  /// Shares `other`'s wall particles (an evaluator of the same geometry).
  void copy_walls_from(const ForceEvaluator& other) { walls_ = other.walls_; }
  bool has_walls() const { return walls_ != nullptr; }
  /// Generalised walls: their particles as the neighbours of the fluid particles of
  /// `particles` (walls.hpp), for a pass between evaluations (particle shifting), with their
  /// pressure, density and ghost velocity extrapolated afresh from those particles as they
  /// are (`grid` built on them, as for evaluate()), so that they depend on that state alone
  /// (a resumed run gets the same bits); none without generalised walls. The next
  /// evaluation extrapolates again.
  std::optional<WallNeighbours> wall_neighbours(const Particles& particles,
                                                const NeighborGrid& grid);

  /// The wall potential energy sum_i m_i sum_w phi(r_iw) of the first `fluid_count`
  /// particles of `particles` (the fluid ones), phi of WallForceLaw [energy]. A pure
  /// function of the positions; serial sum in memory order, so the same for any threads.
  double wall_energy(const Particles& particles, std::size_t fluid_count) const;

  /// The parts of evaluate(), for benchmarks (same preconditions; force_sweep() uses the
  /// p/rho^2 and the common mass of the last density_sweep(), on the same particles).
  void density_sweep(Particles& particles, const NeighborGrid& grid);
  double force_sweep(Particles& particles, const NeighborGrid& grid);
  /// Adds the wall force (and, with WallParams::in_density, the walls' pressure term and
  /// density rate), or the terms of generalised walls (WallModel::generalised), and the
  /// body force to the accelerations of force_sweep(). Returns the heating rate of the
  /// generalised walls: minus the power with which they change the fluid's kinetic and
  /// internal energy (their pressure is extrapolated, not derived from a potential, and a
  /// sliding lid does work), so that total_energy stays a check of the time integration; 0
  /// for the repulsive walls, whose potential is counted in wall_energy().
  double external_sweep(Particles& particles, const NeighborGrid& grid);

  /// Whether evaluate() computes Antuono's renormalised density gradient (continuity density
  /// with that diffusion form), the one pair sweep before its force sweep.
  bool needs_density_gradient() const {
    return model_.density_method == DensityMethod::continuity && model_.diffusion.active() &&
           model_.diffusion.form == DensityDiffusion::antuono;
  }
  /// That gradient now, from the particles' densities as they are, for the next evaluate()
  /// on the same grid and positions (which then does not compute it again), with the
  /// summation density's unnormalised pair sums added to `summation` in the same sweep
  /// (sweeps::GradientPairs::summation: density_pairs()'s bits, uniform false, the model's
  /// kernel). For particle shifting's mean density change (Simulation), which is added to
  /// every density between this and evaluate(): the gradient then sees the densities before
  /// that uniform change, whose differences it does not alter and whose volumes it scales
  /// by about 5e-6 a step on the default vortex, a common factor of both of its sums.
  /// Requires needs_density_gradient().
  void prepare_density_gradient(const Particles& particles, const NeighborGrid& grid,
                                double* summation);

  const ForceModel& model() const { return model_; }
  /// The OpenMP threads of the following evaluations (ForceModel::threads).
  void set_threads(int threads) { model_.threads = threads; }

 private:
  ForceModel model_;
  std::vector<double> pressure_over_rho2_;  ///< (p - pb) / rho^2 of the last density sweep
  double common_mass_ = 0.0;     ///< the last density sweep's particles' common mass; 0: unequal
  std::vector<double> heating_;  ///< m_i sum_j m_j Pi_ij v_ij . grad W (viscosity), diffusion
  /// The renormalised density gradient <grad rho>^L (Antuono et al. 2010), for that diffusion
  /// form only (the others' G is zero, and their sweep reads none).
  std::vector<double> density_gradient_x_, density_gradient_y_;
  /// density_gradient()'s volumes and the five sums of its sweep (GradientPairs), [6 n].
  std::vector<double> gradient_scratch_;
  std::vector<double> inverse_density_;    ///< 1 / rho for the diffusion's pair terms
  std::vector<double> diffusion_density_;  ///< 2 C rho for them (sweeps::ForcePairs)
  /// Set by prepare_density_gradient(), taken by the next force_sweep().
  bool gradient_prepared_ = false;
  void density_gradient(const Particles& particles, const NeighborGrid& grid,
                        double* summation = nullptr);
  /// Generalised walls: the pressure, density and (no-slip) velocity of every wall particle
  /// from the fluid around it (WallModel::generalised), into the wall_ arrays below.
  void extrapolate_walls(const Particles& particles, const NeighborGrid& grid);
  /// Generalised walls: extrapolate_walls(), then their terms on every fluid particle;
  /// returns their heating rate (external_sweep()).
  double generalised_wall_sweep(Particles& particles, const NeighborGrid& grid);
  /// Per wall particle (in the walls' cell order), each evaluation: (p_w - pb) / rho_w^2,
  /// rho_w, and the velocity v~_w of the viscous terms.
  std::vector<double> wall_p_over_rho2_, wall_density_, wall_ghost_vx_, wall_ghost_vy_;
  std::vector<double> wall_volume_;   ///< m_w / rho_w (wall_neighbours())
  std::vector<double> wall_heating_;  ///< per fluid particle, of generalised walls
  struct Walls;
  std::shared_ptr<const Walls> walls_;  ///< null: no walls
};

}  // namespace sph

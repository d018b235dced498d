#pragma once
// Small periodic states shared by the core tests, built through the core's own lattice
// builder (the same path the scenes take).

#include <array>
#include <cmath>
#include <numbers>

#include "sph/lattice.hpp"
#include "sph/neighbor_grid.hpp"
#include "sph/simulation.hpp"

namespace sph::testing {

constexpr double kPi = std::numbers::pi;

struct State {
  SimulationParams params;
  Particles particles;
};

/// A periodic box filled with a lattice, velocity from `velocity`, masses for `kernel`.
inline State lattice_state(double width, double height, double spacing,
                           const VelocityFunction& velocity, double jitter = 0.0,
                           Lattice lattice = Lattice::square, double h_over_dx = 1.2,
                           KernelKind kernel = KernelKind::cubic_spline) {
  State s;
  s.params.kernel = kernel;
  s.params.domain.width = width;
  s.params.domain.height = height;
  LatticeParams lp;
  lp.spacing = spacing;
  lp.h_over_dx = h_over_dx;
  lp.jitter = jitter;
  lp.seed = 42;
  lp.lattice = lattice;
  s.particles = build_lattice(
      s.params, lp, [](double, double) { return true; }, velocity);
  return s;
}

/// A smooth periodic flow of several Fourier modes (not divergence free, so it compresses
/// the fluid and exercises pressure, internal energy and viscosity).
inline std::array<double, 2> several_modes(double x, double y) {
  const double u = 0.6 * std::sin(2 * kPi * x) * std::cos(2 * kPi * y) +
                   0.3 * std::cos(4 * kPi * y + 0.5) + 0.2 * std::sin(2 * kPi * (x + 2 * y));
  const double v = -0.5 * std::cos(2 * kPi * x) * std::sin(2 * kPi * y) +
                   0.25 * std::sin(4 * kPi * x + 1.0) + 0.15 * std::cos(2 * kPi * (2 * x - y));
  return {u, v};
}

/// Inviscid Taylor-Green vortex, U = 1, in the unit box.
inline std::array<double, 2> taylor_green(double x, double y) {
  return {-std::cos(2 * kPi * x) * std::sin(2 * kPi * y),
          std::sin(2 * kPi * x) * std::cos(2 * kPi * y)};
}

inline std::array<double, 2> at_rest(double, double) {
  return {0.0, 0.0};
}

/// Sorts `p` into the cell order of `grid` and rebuilds the grid on the sorted positions:
/// the precondition of the pair sweeps and the shifter (Simulation does it every step).
inline void sort_by_cell(Particles& p, NeighborGrid& grid) {
  grid.build(p.x.data(), p.y.data(), p.size());
  p.permute(grid.sorted());
  grid.build(p.x.data(), p.y.data(), p.size());
}

/// Advances until t_end; returns false if the run diverged.
inline bool run_to_end(Simulation& sim) {
  while (sim.time() < sim.params().time.t_end * (1.0 - 1e-12)) {
    if (sim.step() != StepStatus::ok) return false;
  }
  return true;
}

}  // namespace sph::testing

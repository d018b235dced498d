#include "lattice.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "kernel.hpp"
#include "neighbor_grid.hpp"

namespace sph {

LatticeLayout lattice_layout(const Domain& domain, const LatticeParams& params) {
  if (!(params.spacing > 0.0)) throw std::invalid_argument("particle spacing must be positive");
  if (!(domain.width > 0.0) || !(domain.height > 0.0)) {
    throw std::invalid_argument("domain size must be positive");
  }
  LatticeLayout layout;
  layout.columns = static_cast<int>(std::lround(domain.width / params.spacing));
  if (params.lattice == Lattice::square) {
    layout.rows = static_cast<int>(std::lround(domain.height / params.spacing));
  } else {
    // Hexagonal rows are sqrt(3)/2 dx apart; an even row count lets the staggered
    // pattern continue across the periodic edge.
    const double row_step = params.spacing * std::sqrt(3.0) / 2.0;
    layout.rows = 2 * static_cast<int>(std::lround(domain.height / (2.0 * row_step)));
  }
  if (layout.columns < 2 || layout.rows < 2) {
    throw std::invalid_argument("particle spacing leaves fewer than 2 lattice sites on an axis");
  }
  layout.step_x = domain.width / layout.columns;
  layout.step_y = domain.height / layout.rows;
  layout.offset_x = params.lattice == Lattice::hex ? 0.5 * layout.step_x : 0.0;
  layout.spacing = layout.step_x;
  return layout;
}

double lattice_mass(const LatticeLayout& layout, double smoothing_length, double rest_density,
                    KernelKind kind) {
  // The lattice is a Bravais lattice with basis (step_x, 0) and (offset_x, step_y), so the
  // kernel sum (S-11) is the same at every site; m = rho0 / sum_j W(r_0j).
  const Kernel kernel(kind, smoothing_length);
  const double support = kernel.support_radius();
  const int reach_y = static_cast<int>(std::ceil(support / layout.step_y)) + 1;
  const int reach_x = static_cast<int>(std::ceil(support / layout.step_x)) + 2;
  double sum = 0.0;
  for (int j = -reach_y; j <= reach_y; ++j) {
    for (int i = -reach_x; i <= reach_x; ++i) {
      const double dx = i * layout.step_x + j * layout.offset_x;
      const double dy = j * layout.step_y;
      sum += kernel.value(std::hypot(dx, dy));
    }
  }
  return rest_density / sum;
}

Particles build_lattice(SimulationParams& sim, const LatticeParams& params,
                        const FillFunction& fill, const VelocityFunction& velocity) {
  if (!(params.h_over_dx > 0.0)) throw std::invalid_argument("h_over_dx must be positive");
  if (!(params.jitter >= 0.0 && params.jitter < 0.5)) {
    throw std::invalid_argument("jitter must lie in [0, 0.5)");
  }
  const Domain& domain = sim.domain;
  const LatticeLayout layout = lattice_layout(domain, params);
  sim.smoothing_length = params.h_over_dx * layout.spacing;
  const double mass =
      lattice_mass(layout, sim.smoothing_length, sim.fluid.rest_density, sim.kernel);

  std::mt19937_64 random(params.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double amplitude = params.jitter * layout.spacing;

  // Along a periodic axis the sites sit at (i + 1/2) step and tile the period; along a
  // closed one at i step, i = 1 .. n - 1, so that the outermost sites are one step (the
  // default wall cutoff r0) from repulsive walls on the edges; with generalised walls at
  // (i + 1/2) step too, the walls' sites continuing the lattice beyond the edges.
  const bool centred = sim.walls.generalised();
  const bool centred_x = domain.periodic_x || centred, centred_y = domain.periodic_y || centred;
  const int columns = centred_x ? layout.columns : layout.columns - 1;
  const int rows = centred_y ? layout.rows : layout.rows - 1;
  const double first_x = centred_x ? 0.5 : 1.0;
  const double first_y = centred_y ? 0.5 : 1.0;

  Particles particles;
  for (int row = 0; row < rows; ++row) {
    for (int column = 0; column < columns; ++column) {
      double x = (column + first_x) * layout.step_x + (row % 2) * layout.offset_x;
      const double y0 = (row + first_y) * layout.step_y;
      if (x >= domain.width) x -= domain.width;
      if (!fill(x, y0)) continue;
      double y = y0;
      if (amplitude > 0.0) {
        // Two draws per filled site, in site order: the same seed gives the same lattice.
        x += amplitude * unit(random);
        y += amplitude * unit(random);
        // Wrapped along a periodic axis, kept inside along a closed one.
        if (domain.periodic_x) {
          x = wrap_periodic(x, domain.width);
        } else {
          x = std::clamp(x, 0.0, domain.width);
        }
        if (domain.periodic_y) {
          y = wrap_periodic(y, domain.height);
        } else {
          y = std::clamp(y, 0.0, domain.height);
        }
      }
      const auto [u, v] = velocity(x, y);
      particles.x.push_back(x);
      particles.y.push_back(y);
      particles.vx.push_back(u);
      particles.vy.push_back(v);
    }
  }
  const std::size_t n = particles.x.size();
  if (n == 0) throw std::invalid_argument("the fill region selects no lattice site");
  std::vector<double> x = std::move(particles.x), y = std::move(particles.y);
  std::vector<double> vx = std::move(particles.vx), vy = std::move(particles.vy);
  particles.resize(n);
  particles.x = std::move(x);
  particles.y = std::move(y);
  particles.vx = std::move(vx);
  particles.vy = std::move(vy);
  for (std::size_t i = 0; i < n; ++i) {
    particles.mass[i] = mass;
    particles.density[i] = sim.fluid.rest_density;
    particles.id[i] = static_cast<std::uint32_t>(i);
  }
  return particles;
}

}  // namespace sph

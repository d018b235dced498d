#include "vorticity.hpp"

#include <cmath>
#include <cstddef>

#include "kernel.hpp"
#include "neighbor_grid.hpp"

namespace sph {

std::vector<double> vorticity(const Particles& p, const Domain& domain, double smoothing_length) {
  const std::size_t n = p.size();
  std::vector<double> omega(n, 0.0);
  if (n == 0) return omega;
  const CubicSpline kernel(smoothing_length);
  const double support = kernel.support_radius();
  NeighborGrid grid(domain, support, 1);
  grid.build(p.x.data(), p.y.data(), n);
  const auto is_wall = [&p](std::size_t i) {
    return !p.kind.empty() && p.kind[i] == ParticleKind::wall;
  };
  const double hw = 0.5 * domain.width, hh = 0.5 * domain.height;
  for (std::size_t i = 0; i < n; ++i) {
    if (is_wall(i)) continue;
    double sum = 0.0;
    grid.for_each_candidate(grid.particle_cell()[i], [&](std::uint32_t j, double sx, double sy) {
      if (j == i || is_wall(j)) return;
      double dx = (p.x[i] - p.x[j]) - sx;
      double dy = (p.y[i] - p.y[j]) - sy;
      if (domain.periodic_x) dx = min_image(dx, domain.width, hw);
      if (domain.periodic_y) dy = min_image(dy, domain.height, hh);
      const double r = std::hypot(dx, dy);
      if (r >= support) return;
      // grad_i W_ij = F(r) (r_i - r_j); (v_ij x grad_i W_ij)_z = F (u_ij dy - v_ij dx).
      const double f = kernel.gradient_factor(r) * p.mass[j] / p.density[j];
      sum += f * ((p.vx[i] - p.vx[j]) * dy - (p.vy[i] - p.vy[j]) * dx);
    });
    omega[i] = sum;
  }
  return omega;
}

}  // namespace sph

#include "vorticity.hpp"

#include <cmath>
#include <cstddef>

#include "kernel.hpp"
#include "neighbor_grid.hpp"

namespace sph {

namespace {

/// sum_j (m_j / rho_j) F(r_ij) term(i, j, dx, dy) over the fluid neighbours j within 2h of
/// each fluid particle i, (dx, dy) = r_i - r_j (minimum image); 0 for walls.
template <class Term>
std::vector<double> gradient_sum(const Particles& p, const Domain& domain, double h, Term term) {
  const std::size_t n = p.size();
  std::vector<double> out(n, 0.0);
  if (n == 0) return out;
  const CubicSpline kernel(h);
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
      sum += kernel.gradient_factor(r) * p.mass[j] / p.density[j] * term(i, j, dx, dy);
    });
    out[i] = sum;
  }
  return out;
}

}  // namespace

std::vector<double> vorticity(const Particles& p, const Domain& domain, double smoothing_length) {
  // grad_i W_ij = F(r) (r_i - r_j); (v_ij x grad_i W_ij)_z = F (u_ij dy - v_ij dx).
  return gradient_sum(p, domain, smoothing_length,
                      [&p](std::size_t i, std::size_t j, double dx, double dy) {
                        return (p.vx[i] - p.vx[j]) * dy - (p.vy[i] - p.vy[j]) * dx;
                      });
}

std::vector<double> divergence(const Particles& p, const Domain& domain, double smoothing_length) {
  return gradient_sum(p, domain, smoothing_length,
                      [&p](std::size_t i, std::size_t j, double dx, double dy) {
                        return -((p.vx[i] - p.vx[j]) * dx + (p.vy[i] - p.vy[j]) * dy);
                      });
}

}  // namespace sph

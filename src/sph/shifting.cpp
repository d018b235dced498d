#include "shifting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "parallel.hpp"

namespace sph {

namespace {

/// U^2 = max_i |v_i|^2 (a max is exact in any order, so the same for any thread count),
/// and V_i = m_i / rho_i into `volume`, once per particle rather than once per pair: one pass.
double max_speed_squared_and_volumes(const Particles& p, std::int64_t n, int threads,
                                     double* volume) {
  const double *vx = p.vx.data(), *vy = p.vy.data(), *mass = p.mass.data();
  const double* density = p.density.data();
  double max_v2 = 0.0;
  const int team = thread_count(threads);
#pragma omp parallel for reduction(max : max_v2) schedule(dynamic, kIndexChunk) num_threads(team)
  for (std::int64_t i = 0; i < n; ++i) {
    max_v2 = std::max(max_v2, vx[i] * vx[i] + vy[i] * vy[i]);
    volume[i] = mass[i] / density[i];
  }
  return max_v2;
}

}  // namespace

ParticleShifter::ParticleShifter(const ShiftingParams& params, double smoothing_length,
                                 double rest_density, int threads, sweeps::Isa isa)
    : params_(params),
      smoothing_length_(smoothing_length),
      rest_density_(rest_density),
      threads_(threads),
      isa_(isa) {}

void ParticleShifter::apply(Particles& particles, std::size_t fluid, const NeighborGrid& grid,
                            double dt, double* extra_vx, double* extra_vy) {
  // The pair loop writes the sums of every particle in the grid.
  if (grid.cell_start().back() != fluid) {
    throw std::invalid_argument("ParticleShifter::apply: the grid must hold the fluid particles");
  }
  const auto n = static_cast<std::int64_t>(fluid);
  // Every entry is written below (no zeroing pass).
  shift_x_.resize(fluid);
  shift_y_.resize(fluid);
  volume_.resize(fluid);
  sums_.resize(fluid);
  double* volume = volume_.data();

  const double max_v2 = max_speed_squared_and_volumes(particles, n, threads_, volume);
  const double h = smoothing_length_;
  // Sun et al. (2017) eq. 7: CFL Ma (2h)^2 = 4 h U dt at dt = CFL h / c; A = 4 is theirs.
  const double diffusion = params_.coefficient * h * std::sqrt(max_v2) * dt;
  if (diffusion == 0.0) return;  // at rest: nothing moves (and no division below)

  // The cubic spline whatever the scene's kernel (SimulationParams::kernel): the shift only
  // regularises the arrangement.
  sweeps::shift_pairs({.grid = &grid,
                       .threads = thread_count(threads_),
                       .smoothing_length = h,
                       .rest_density = rest_density_,
                       .anti_clumping = params_.anti_clumping,
                       .anti_clumping_exponent = params_.anti_clumping_exponent,
                       .x = particles.x.data(),
                       .y = particles.y.data(),
                       .vx = particles.vx.data(),
                       .vy = particles.vy.data(),
                       .mass = particles.mass.data(),
                       .volume = volume,
                       .sums = sums_.data(),
                       .correct_velocity = params_.correct_velocity,
                       .kernel = KernelKind::cubic_spline},
                      isa_);

  apply_shifts(particles, n, diffusion, extra_vx, extra_vy);
}

// Positions and velocities only now, after the pair loop has read every old one.
void ParticleShifter::apply_shifts(Particles& particles, std::int64_t n, double diffusion,
                                   double* extra_vx, double* extra_vy) {
  double* x = particles.x.data();
  double* y = particles.y.data();
  double* vx = particles.vx.data();
  double* vy = particles.vy.data();
  double* shift_x = shift_x_.data();
  double* shift_y = shift_y_.data();
  const sweeps::ShiftSums* sums = sums_.data();
  const double cap = params_.max_shift * smoothing_length_;
  const bool correct = params_.correct_velocity;
#pragma omp parallel for schedule(dynamic, kIndexChunk) num_threads(thread_count(threads_))
  for (std::int64_t i = 0; i < n; ++i) {
    const sweeps::ShiftSums& s = sums[i];
    // dr_i = -D sum_j V_j [1 + R (W_ij / W(dx_i))^n] grad_i W_ij, |dr_i| <= max_shift h.
    double sx = -diffusion * s.gradient_x, sy = -diffusion * s.gradient_y;
    const double length = std::hypot(sx, sy);
    if (length > cap) {
      sx *= cap / length;
      sy *= cap / length;
    }
    shift_x[i] = sx;
    shift_y[i] = sy;
    x[i] += sx;
    y[i] += sy;
    if (!correct) continue;
    // grad v = U L with L = B^-1 (first-order consistent gradient); B is ~I on a regular
    // arrangement. A singular B (an isolated particle) falls back to the plain gradient.
    const double det = s.moment_xx * s.moment_yy - s.moment_xy * s.moment_yx;
    double lxx = 1.0, lxy = 0.0, lyx = 0.0, lyy = 1.0;
    if (std::abs(det) > 1e-6) {
      lxx = s.moment_yy / det;
      lxy = -s.moment_xy / det;
      lyx = -s.moment_yx / det;
      lyy = s.moment_xx / det;
    }
    // (grad v)_ab = d v_a / d x_b = sum_c U_ac L_cb.
    const double gxx = s.velocity_xx * lxx + s.velocity_xy * lyx;
    const double gxy = s.velocity_xx * lxy + s.velocity_xy * lyy;
    const double gyx = s.velocity_yx * lxx + s.velocity_yy * lyx;
    const double gyy = s.velocity_yx * lxy + s.velocity_yy * lyy;
    // v_i <- v_i + (dr_i . grad) v_i (Lind et al. 2012).
    const double dvx = gxx * sx + gxy * sy, dvy = gyx * sx + gyy * sy;
    vx[i] += dvx;
    vy[i] += dvy;
    if (extra_vx != nullptr) extra_vx[i] += dvx;
    if (extra_vy != nullptr) extra_vy[i] += dvy;
  }
}

}  // namespace sph

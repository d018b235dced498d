#include "shifting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "parallel.hpp"

namespace sph {

namespace {

/// U^2 = max_i |v_i|^2: a max is exact in any order, so the same for any thread count.
double max_speed_squared(const double* vx, const double* vy, std::int64_t n, int threads) {
  double max_v2 = 0.0;
  const int team = thread_count(threads);
#pragma omp parallel for reduction(max : max_v2) schedule(dynamic, kIndexChunk) num_threads(team)
  for (std::int64_t i = 0; i < n; ++i)
    max_v2 = std::max(max_v2, vx[i] * vx[i] + vy[i] * vy[i]);
  return max_v2;
}

}  // namespace

ParticleShifter::ParticleShifter(const ShiftingParams& params, double smoothing_length,
                                 double rest_density, int threads)
    : params_(params), kernel_(smoothing_length), rest_density_(rest_density), threads_(threads) {}

void ParticleShifter::apply(Particles& particles, std::size_t fluid, const NeighborGrid& grid,
                            double dt, double* extra_vx, double* extra_vy) {
  const auto n = static_cast<std::int64_t>(fluid);
  // Every entry is written by the gather below (no zeroing pass).
  shift_x_.resize(fluid);
  shift_y_.resize(fluid);
  dvx_.resize(fluid);
  dvy_.resize(fluid);
  double* x = particles.x.data();
  double* y = particles.y.data();
  double* vx = particles.vx.data();
  double* vy = particles.vy.data();
  const double* mass = particles.mass.data();
  const double* density = particles.density.data();

  const double max_v2 = max_speed_squared(vx, vy, n, threads_);
  const double h = kernel_.smoothing_length();
  // Sun et al. (2017) eq. 7: CFL Ma (2h)^2 = 4 h U dt at dt = CFL h / c; A = 4 is theirs.
  const double diffusion = params_.coefficient * h * std::sqrt(max_v2) * dt;
  if (diffusion == 0.0) return;  // at rest: nothing moves (and no division below)
  const double support2 = kernel_.support_radius() * kernel_.support_radius();
  const double cap = params_.max_shift * h;
  const double r_coeff = params_.anti_clumping, exponent = params_.anti_clumping_exponent;
  const bool correct = params_.correct_velocity;
  // ratio^n: by multiplication for a small whole n (Sun et al.'s 4), std::pow otherwise; the
  // pair loop's most expensive term otherwise.
  // (The range test comes first: a huge exponent must not be converted to int.)
  const bool by_multiplication =
      exponent >= 1.0 && exponent <= 8.0 && exponent == std::floor(exponent);
  const int whole = by_multiplication ? static_cast<int>(exponent) : 0;
  auto power = [&](double ratio) {
    if (!by_multiplication) return std::pow(ratio, exponent);
    double result = ratio;
    for (int k = 1; k < whole; ++k)
      result *= ratio;
    return result;
  };
  const auto& start = grid.cell_start();
  const std::int64_t cells = grid.cell_count();

  // Gather over the full stencil: each particle sums its own neighbours in cell order and
  // writes only its own entries, so any thread count gives the same bits.
#pragma omp parallel for schedule(dynamic, kCellChunk) num_threads(thread_count(threads_))
  for (std::int64_t c = 0; c < cells; ++c) {
    const auto cell = static_cast<std::uint32_t>(c);
    const Stencil stencil = grid.stencil(cell);
    for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
      const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i];
      // W(dx_i), dx_i = sqrt(m_i / rho0): the particle's own spacing.
      const double inv_w_ref = 1.0 / kernel_.value(std::sqrt(mass[i] / rest_density_));
      double gx = 0.0, gy = 0.0;                          // sum V_j [1 + R (W/W_ref)^n] grad W
      double bxx = 0.0, bxy = 0.0, byx = 0.0, byy = 0.0;  // sum V_j (r_j - r_i) (x) grad W
      double uxx = 0.0, uxy = 0.0, uyx = 0.0, uyy = 0.0;  // sum V_j (v_j - v_i) (x) grad W
      for (const StencilSegment& s : stencil) {
        const std::uint32_t end = start[s.last_cell + 1];
        for (std::uint32_t j = start[s.first_cell]; j < end; ++j) {
          if (j == i) continue;
          const double dx = (xi - x[j]) - s.shift_x, dy = (yi - y[j]) - s.shift_y;  // r_i - r_j
          const double r2 = dx * dx + dy * dy;
          if (r2 >= support2) continue;
          const double r = std::sqrt(r2);
          const double volume = mass[j] / density[j];
          const double f = kernel_.gradient_factor(r);  // grad_i W_ij = f (r_i - r_j)
          const double gwx = f * dx, gwy = f * dy;
          const double ratio = kernel_.value(r) * inv_w_ref;
          const double weight = volume * (1.0 + r_coeff * power(ratio));
          gx += weight * gwx;
          gy += weight * gwy;
          if (!correct) continue;
          bxx -= volume * dx * gwx;
          bxy -= volume * dx * gwy;
          byx -= volume * dy * gwx;
          byy -= volume * dy * gwy;
          const double dvx = vx[j] - vxi, dvy = vy[j] - vyi;
          uxx += volume * dvx * gwx;
          uxy += volume * dvx * gwy;
          uyx += volume * dvy * gwx;
          uyy += volume * dvy * gwy;
        }
      }
      double sx = -diffusion * gx, sy = -diffusion * gy;
      const double length = std::hypot(sx, sy);
      if (length > cap) {
        sx *= cap / length;
        sy *= cap / length;
      }
      shift_x_[i] = sx;
      shift_y_[i] = sy;
      if (!correct) {
        dvx_[i] = dvy_[i] = 0.0;
        continue;
      }
      // grad v = U L with L = B^-1 (first-order consistent gradient); B is ~I on a regular
      // arrangement. A singular B (an isolated particle) falls back to the plain gradient.
      const double det = bxx * byy - bxy * byx;
      double lxx = 1.0, lxy = 0.0, lyx = 0.0, lyy = 1.0;
      if (std::abs(det) > 1e-6) {
        lxx = byy / det;
        lxy = -bxy / det;
        lyx = -byx / det;
        lyy = bxx / det;
      }
      // (grad v)_ab = d v_a / d x_b = sum_c U_ac L_cb.
      const double gxx = uxx * lxx + uxy * lyx, gxy = uxx * lxy + uxy * lyy;
      const double gyx = uyx * lxx + uyy * lyx, gyy = uyx * lxy + uyy * lyy;
      dvx_[i] = gxx * sx + gxy * sy;
      dvy_[i] = gyx * sx + gyy * sy;
    }
  }

  apply_shifts(particles, n, extra_vx, extra_vy);
}

// Positions and velocities only now, after every particle has read the old ones.
void ParticleShifter::apply_shifts(Particles& particles, std::int64_t n, double* extra_vx,
                                   double* extra_vy) const {
  double* x = particles.x.data();
  double* y = particles.y.data();
  double* vx = particles.vx.data();
  double* vy = particles.vy.data();
#pragma omp parallel for schedule(dynamic, kIndexChunk) num_threads(thread_count(threads_))
  for (std::int64_t i = 0; i < n; ++i) {
    x[i] += shift_x_[i];
    y[i] += shift_y_[i];
    vx[i] += dvx_[i];
    vy[i] += dvy_[i];
    if (extra_vx != nullptr) extra_vx[i] += dvx_[i];
    if (extra_vy != nullptr) extra_vy[i] += dvy_[i];
  }
}

}  // namespace sph

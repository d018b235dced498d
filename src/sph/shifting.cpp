#include "shifting.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "parallel.hpp"

namespace sph {

namespace {

/// The cubic spline whatever the scene's kernel (SimulationParams::kernel): the shift only
/// regularises the arrangement.
constexpr KernelKind kShiftKernel = KernelKind::cubic_spline;

}  // namespace

ParticleShifter::ParticleShifter(const ShiftingParams& params, double smoothing_length,
                                 double rest_density, int threads, sweeps::Isa isa)
    : params_(params),
      smoothing_length_(smoothing_length),
      rest_density_(rest_density),
      threads_(threads),
      isa_(isa) {}

sweeps::ShiftSums ParticleShifter::sum_arrays() {
  return {sums_[0].data(), sums_[1].data(), sums_[2].data(), sums_[3].data(), sums_[4].data(),
          sums_[5].data(), sums_[6].data(), sums_[7].data(), sums_[8].data()};
}

void ParticleShifter::apply(Particles& particles, std::size_t fluid, const NeighborGrid& grid,
                            double dt, double* extra_vx, double* extra_vy,
                            const Summation* summation, const WallNeighbours* walls) {
  // The pair loop adds to the sums of every particle in the grid.
  if (grid.cell_start().back() != fluid) {
    throw std::invalid_argument("ParticleShifter::apply: the grid must hold the fluid particles");
  }
  const auto n = static_cast<std::int64_t>(fluid);
  shift_x_.resize(fluid);
  shift_y_.resize(fluid);
  volume_.resize(fluid);
  inverse_reference_.resize(fluid);
  for (std::vector<double>& sum : sums_)
    sum.resize(fluid);
  const double h = smoothing_length_;
  const double inv_h = 1.0 / h, rest_density = rest_density_;
  const double *vx = particles.vx.data(), *vy = particles.vy.data();
  const double *mass = particles.mass.data(), *density = particles.density.data();
  double *volume = volume_.data(), *inverse_reference = inverse_reference_.data();
  const sweeps::ShiftSums sums = sum_arrays();
  const bool correct = params_.correct_velocity;

  // One pass: U^2 = max_i |v_i|^2 (a max is exact in any order, so the same for any thread
  // count); the pair loop's inputs once per particle rather than once per pair, V_i = m_i /
  // rho_i and 1 / f(dx_i / h) with dx_i = sqrt(m_i / rho0), the particle's own spacing; its
  // sums zeroed.
  double max_v2 = 0.0;
  const int team = thread_count(threads_);
  ChunkQueue queue(n, kIndexChunk, team);
#pragma omp parallel reduction(max : max_v2) num_threads(team)
  queue.run([&](std::int64_t i) {
    max_v2 = std::max(max_v2, vx[i] * vx[i] + vy[i] * vy[i]);
    volume[i] = mass[i] / density[i];
    inverse_reference[i] = with_shape(kShiftKernel, [&](auto shape) {
      return 1.0 / shape.value(std::sqrt(mass[i] / rest_density) * inv_h);
    });
    sums.gradient_x[i] = sums.gradient_y[i] = 0.0;
    if (correct) {
      sums.moment_xx[i] = sums.moment_xy[i] = sums.moment_yy[i] = 0.0;
      sums.velocity_xx[i] = sums.velocity_xy[i] = sums.velocity_yx[i] = sums.velocity_yy[i] = 0.0;
    }
  });
  // Sun et al. (2017) eq. 7: CFL Ma (2h)^2 = 4 h U dt at dt = CFL h / c; A = 4 is theirs.
  const double diffusion = params_.coefficient * h * std::sqrt(max_v2) * dt;
  if (diffusion == 0.0) {  // at rest: nothing moves (and no division below)
    if (summation != nullptr) {
      sweeps::density_pairs({.grid = &grid,
                             .threads = thread_count(threads_),
                             .smoothing_length = h,
                             .x = particles.x.data(),
                             .y = particles.y.data(),
                             .mass = mass,
                             .sum = summation->sum,
                             .uniform = false,
                             .kernel = summation->kernel},
                            isa_);
    }
    return;
  }

  sweeps::shift_pairs({.grid = &grid,
                       .threads = thread_count(threads_),
                       .smoothing_length = h,
                       .anti_clumping = params_.anti_clumping,
                       .anti_clumping_exponent = params_.anti_clumping_exponent,
                       .x = particles.x.data(),
                       .y = particles.y.data(),
                       .vx = vx,
                       .vy = vy,
                       .volume = volume,
                       .inverse_reference = inverse_reference,
                       .sums = sums,
                       .correct_velocity = correct,
                       .kernel = kShiftKernel,
                       .mass = mass,
                       .summation = summation != nullptr ? summation->sum : nullptr,
                       .summation_kernel = summation != nullptr ? summation->kernel : kShiftKernel},
                      isa_);
  if (walls != nullptr) add_wall_sums(particles, grid, *walls);

  apply_shifts(particles, n, diffusion, extra_vx, extra_vy);
}

// The terms of shift_impl (pair_sweeps.inl) for a fluid particle i and a wall particle w,
// d = r_i - r_w, g = grad_i W_iw = F d: the gradient gains V_w [1 + R (f_iw / f_ref,i)^n] g,
// B gains -V_w d (x) g and U gains V_w (v~_w - v_i) (x) g. Scalar: only the cells near a
// wall, a strip of the box, have any.
void ParticleShifter::add_wall_sums(const Particles& particles, const NeighborGrid& grid,
                                    const WallNeighbours& walls) {
  const double h = smoothing_length_;
  const double inv_h = 1.0 / h;
  const double support2 = 4.0 * h * h;
  const double anti_clumping = params_.anti_clumping;
  const double exponent = params_.anti_clumping_exponent;
  const int whole = exponent >= 1.0 && exponent <= 8.0 && exponent == std::floor(exponent)
                        ? static_cast<int>(exponent)
                        : 0;
  const bool correct = params_.correct_velocity;
  const double *x = particles.x.data(), *y = particles.y.data();
  const double *vx = particles.vx.data(), *vy = particles.vy.data();
  const double* inverse_reference = inverse_reference_.data();
  const sweeps::ShiftSums sums = sum_arrays();
  const std::uint32_t* start = grid.cell_start().data();
  const std::uint32_t* wall_start = walls.grid->cell_start().data();
  const auto cells = static_cast<std::int64_t>(grid.cell_count());
  with_shape(kShiftKernel, [&](auto shape) {
    using Shape = decltype(shape);
    const double gradient_norm = Shape::kSigma / (h * h * h);
    parallel_for(cells, thread_count(threads_), kCellChunk, [&](std::int64_t c) {
      const auto cell = static_cast<std::uint32_t>(c);
      if (walls.near[cell] == 0) return;
      const Stencil stencil = walls.grid->stencil(cell);
      for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
        const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i];
        double gx = 0.0, gy = 0.0, bxx = 0.0, bxy = 0.0, byy = 0.0;
        double uxx = 0.0, uxy = 0.0, uyx = 0.0, uyy = 0.0;
        for (const StencilSegment& s : stencil) {
          for (std::uint32_t w = wall_start[s.first_cell]; w < wall_start[s.last_cell + 1]; ++w) {
            const double dx = (xi - walls.x[w]) - s.shift_x, dy = (yi - walls.y[w]) - s.shift_y;
            const double r2 = dx * dx + dy * dy;
            if (r2 >= support2) continue;
            const double r = std::sqrt(r2), q = r * inv_h;
            const double f = Shape::gradient_factor(r, q, gradient_norm, inv_h);
            const double gwx = f * dx, gwy = f * dy;
            const double volume = walls.volume[w];
            const double ratio = Shape::value(q) * inverse_reference[i];
            double power = 1.0;  // ratio^n, by multiplication for a whole n (the usual 4)
            if (whole > 0) {
              for (int k = 0; k < whole; ++k)
                power *= ratio;
            } else {
              power = std::pow(ratio, exponent);
            }
            const double weight = volume * (1.0 + anti_clumping * power);
            gx += weight * gwx;
            gy += weight * gwy;
            if (!correct) continue;
            bxx -= volume * dx * gwx;
            bxy -= volume * dx * gwy;
            byy -= volume * dy * gwy;
            const double dvx = walls.vx[w] - vxi, dvy = walls.vy[w] - vyi;
            uxx += volume * dvx * gwx;
            uxy += volume * dvx * gwy;
            uyx += volume * dvy * gwx;
            uyy += volume * dvy * gwy;
          }
        }
        sums.gradient_x[i] += gx;
        sums.gradient_y[i] += gy;
        if (!correct) continue;
        sums.moment_xx[i] += bxx;
        sums.moment_xy[i] += bxy;
        sums.moment_yy[i] += byy;
        sums.velocity_xx[i] += uxx;
        sums.velocity_xy[i] += uxy;
        sums.velocity_yx[i] += uyx;
        sums.velocity_yy[i] += uyy;
      }
    });
  });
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
  const sweeps::ShiftSums s = sum_arrays();
  const double cap = params_.max_shift * smoothing_length_;
  const bool correct = params_.correct_velocity;
  parallel_for(n, thread_count(threads_), kIndexChunk, [&](std::int64_t i) {
    // dr_i = -D sum_j V_j [1 + R (W_ij / W(dx_i))^n] grad_i W_ij, |dr_i| <= max_shift h.
    double sx = -diffusion * s.gradient_x[i], sy = -diffusion * s.gradient_y[i];
    // |dr| by its square root rather than std::hypot (4 % of a shift at 46k particles):
    // dr ~ D / h ~ U dt is far from overflow and underflow.
    const double length = std::sqrt(sx * sx + sy * sy);
    if (length > cap) {
      sx *= cap / length;
      sy *= cap / length;
    }
    shift_x[i] = sx;
    shift_y[i] = sy;
    x[i] += sx;
    y[i] += sy;
    if (!correct) return;
    // grad v = U L with L = B^-1 (first-order consistent gradient); B is ~I on a regular
    // arrangement. A singular B (an isolated particle) falls back to the plain gradient.
    // B is symmetric: B_yx = B_xy (sweeps::ShiftSums).
    const double bxx = s.moment_xx[i], bxy = s.moment_xy[i], byy = s.moment_yy[i];
    const double det = bxx * byy - bxy * bxy;
    double lxx = 1.0, lxy = 0.0, lyx = 0.0, lyy = 1.0;
    if (std::abs(det) > 1e-6) {
      lxx = byy / det;
      lxy = -bxy / det;
      lyx = -bxy / det;
      lyy = bxx / det;
    }
    // (grad v)_ab = d v_a / d x_b = sum_c U_ac L_cb.
    const double uxx = s.velocity_xx[i], uxy = s.velocity_xy[i];
    const double uyx = s.velocity_yx[i], uyy = s.velocity_yy[i];
    const double gxx = uxx * lxx + uxy * lyx, gxy = uxx * lxy + uxy * lyy;
    const double gyx = uyx * lxx + uyy * lyx, gyy = uyx * lxy + uyy * lyy;
    // v_i <- v_i + (dr_i . grad) v_i (Lind et al. 2012).
    const double dvx = gxx * sx + gxy * sy, dvy = gyx * sx + gyy * sy;
    vx[i] += dvx;
    vy[i] += dvy;
    if (extra_vx != nullptr) extra_vx[i] += dvx;
    if (extra_vy != nullptr) extra_vy[i] += dvy;
  });
}

}  // namespace sph

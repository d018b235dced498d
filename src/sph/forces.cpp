#include "forces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "pair_sweeps.hpp"
#include "parallel.hpp"
#include "spline_pieces.hpp"
#include "walls.hpp"

namespace sph {

namespace {

/// Runs body(cell, k_begin, k_end) for every cell, in chunks of cells shared out dynamically
/// over threads (parallel.hpp's kCellChunk). Each body writes only the entries of the
/// particles in its cell.
template <class Body>
void for_each_cell(const NeighborGrid& grid, int threads, Body&& body) {
  const auto& start = grid.cell_start();
  const std::int64_t cells = grid.cell_count();
  parallel_for(cells, thread_count(threads), kCellChunk, [&](std::int64_t c) {
    const auto cell = static_cast<std::uint32_t>(c);
    body(cell, start[cell], start[cell + 1]);
  });
}

/// The common mass of particles [0, n) when they all have the same (the lattice scenes'
/// case), else 0. The sweeps then sum the pair terms without the masses and multiply once
/// per particle: m sum_j W_ij instead of sum_j m W_ij (the same sum up to rounding).
double uniform_mass(const double* mass, std::int64_t n, int threads) {
  if (n == 0) return 0.0;
  bool equal = true;
  const int team = thread_count(threads);
  ChunkQueue queue(n, kIndexChunk, team);
#pragma omp parallel reduction(&& : equal) num_threads(team)
  queue.run([&](std::int64_t k) { equal = equal && mass[k] == mass[0]; });
  return equal ? mass[0] : 0.0;
}

/// Fourtakas et al. (2019): the hydrostatic density difference rho0 g . (r_j - r_i) / c_s^2
/// of a pair (c_s^2 = dp/drho at rho0) is rho^H_j - rho^H_i = -k . r_ij; k = 0 for the other
/// diffusion forms.
std::array<double, 2> hydrostatic_gradient(const ForceModel& model) {
  if (model.diffusion.form != DensityDiffusion::fourtakas) return {0.0, 0.0};
  const double rho0 = model.rest_density;
  const double factor = rho0 / model.eos.sound_speed_squared(rho0);
  // Along a periodic axis g drives a flow against friction, not a hydrostatic gradient.
  return {model.domain.periodic_x ? 0.0 : factor * model.gravity_x,
          model.domain.periodic_y ? 0.0 : factor * model.gravity_y};
}

}  // namespace

/// The fixed wall particles in the cell order of their own grid, with (generalised walls)
/// their prescribed velocity and whether they are no-slip.
struct ForceEvaluator::Walls {
  NeighborGrid grid;
  std::vector<double> x, y, mass;
  std::vector<double> vx, vy;
  std::vector<std::uint8_t> no_slip;
  /// Per cell of the (fluid's and walls') grid: whether any wall particle lies in its
  /// stencil. The cells away from the walls, most of them, skip the wall terms.
  std::vector<std::uint8_t> near;
};

void ForceEvaluator::set_walls(const double* x, const double* y, const double* mass,
                               std::size_t n) {
  if (n == 0) {
    walls_.reset();
    return;
  }
  auto walls = std::make_shared<Walls>(Walls{
      NeighborGrid(model_.domain, model_.kernel.support_radius()), {}, {}, {}, {}, {}, {}, {}});
  walls->grid.build(x, y, n);
  for (const std::uint32_t k : walls->grid.sorted()) {
    walls->x.push_back(x[k]);
    walls->y.push_back(y[k]);
    walls->mass.push_back(mass[k]);
    const bool generalised = model_.walls.generalised();
    const std::array<double, 2> v = generalised
                                        ? wall_velocity(model_.domain, model_.walls, x[k], y[k])
                                        : std::array<double, 2>{0.0, 0.0};
    walls->vx.push_back(v[0]);
    walls->vy.push_back(v[1]);
    const auto side = static_cast<std::size_t>(wall_side(model_.domain, x[k], y[k]));
    walls->no_slip.push_back(generalised && model_.walls.no_slip[side] ? 1 : 0);
  }
  const auto& start = walls->grid.cell_start();
  walls->near.resize(static_cast<std::size_t>(walls->grid.cell_count()));
  for (std::uint32_t c = 0; c < walls->near.size(); ++c) {
    bool any = false;
    for (const StencilSegment& seg : walls->grid.stencil(c))
      any = any || start[seg.last_cell + 1] > start[seg.first_cell];
    walls->near[c] = any ? 1 : 0;
  }
  walls_ = std::move(walls);
}

std::optional<WallNeighbours> ForceEvaluator::wall_neighbours(const Particles& particles,
                                                              const NeighborGrid& grid) {
  if (!walls_ || !model_.walls.generalised()) return std::nullopt;
  extrapolate_walls(particles, grid);
  return WallNeighbours{.grid = &walls_->grid,
                        .x = walls_->x.data(),
                        .y = walls_->y.data(),
                        .vx = wall_ghost_vx_.data(),
                        .vy = wall_ghost_vy_.data(),
                        .volume = wall_volume_.data(),
                        .near = walls_->near.data()};
}

double ForceEvaluator::wall_energy(const Particles& p, std::size_t fluid_count) const {
  if (!walls_ || model_.walls.generalised()) return 0.0;
  const WallForceLaw law(model_.walls);
  const NeighborGrid& grid = walls_->grid;
  const auto& start = grid.cell_start();
  const double* wx = walls_->x.data();
  const double* wy = walls_->y.data();
  std::vector<double> energy(fluid_count, 0.0);
  const auto n = static_cast<std::int64_t>(fluid_count);
  parallel_for(n, thread_count(model_.threads), kIndexChunk, [&](std::int64_t i) {
    const double xi = p.x[i], yi = p.y[i];
    const auto cell = static_cast<std::uint32_t>(grid.cell_of(xi, yi));
    double phi = 0.0;
    for (const StencilSegment& s : grid.stencil(cell)) {
      for (std::uint32_t j = start[s.first_cell]; j < start[s.last_cell + 1]; ++j) {
        const double dx = (xi - wx[j]) - s.shift_x, dy = (yi - wy[j]) - s.shift_y;
        phi += law.potential(dx * dx + dy * dy);  // (S-22) potential, phi(r0) = 0
      }
    }
    energy[i] = p.mass[i] * phi;
  });
  double sum = 0.0;  // serial, in memory order: deterministic
  for (const double e : energy)
    sum += e;
  return sum;
}

void ForceEvaluator::density_sweep(Particles& p, const NeighborGrid& grid) {
  const auto n = static_cast<std::int64_t>(grid.cell_start().back());
  const double* mass = p.mass.data();
  double* density = p.density.data();
  double* pressure = p.pressure.data();
  pressure_over_rho2_.resize(static_cast<std::size_t>(n));
  double* p_over_rho2 = pressure_over_rho2_.data();
  common_mass_ = uniform_mass(mass, n, model_.threads);
  const double pb = model_.eos.background_pressure();
  auto set_pressure = [&](std::int64_t k) {
    pressure[k] = model_.eos.pressure(density[k]);  // (S-15) or (S-16)
    // The momentum equation's p/rho^2, less the background pressure (FluidParams).
    p_over_rho2[k] = (pressure[k] - pb) / (density[k] * density[k]);
  };
  if (model_.density_method == DensityMethod::continuity) {
    parallel_for(n, thread_count(model_.threads), kIndexChunk,
                 [&](std::int64_t k) { set_pressure(k); });
    return;
  }
  // (S-11) rho_i = sum_j m_j W_ij: the self term m_i (f(0) = 1), then each pair once
  // (pair_sweeps.hpp), then times sigma/h^2.
  const double h = model_.kernel.smoothing_length();
  const double inv_h = 1.0 / h;
  const double value_norm = model_.kernel.sigma() / (h * h);
  const double* x = p.x.data();
  const double* y = p.y.data();
  double* sum = density;
  const double common_mass = common_mass_;
  const bool uniform = common_mass > 0.0;
  const int threads = thread_count(model_.threads);
  parallel_for(n, threads, kIndexChunk, [&](std::int64_t k) { sum[k] = uniform ? 1.0 : mass[k]; });
  sweeps::density_pairs({.grid = &grid,
                         .threads = threads,
                         .smoothing_length = h,
                         .x = x,
                         .y = y,
                         .mass = mass,
                         .sum = sum,
                         .uniform = uniform,
                         .kernel = model_.kernel.kind()});
  // sum[k] is sum_j m_j f(q_ij), or sum_j f(q_ij) when the masses are all common_mass.
  const double sum_mass = uniform ? common_mass : 1.0;

  // Generalised walls always join the density (Adami et al. 2012 sum over all particles).
  const bool wall_density = walls_ && (model_.walls.in_density || model_.walls.generalised());
  if (!wall_density) {
    parallel_for(n, thread_count(model_.threads), kIndexChunk, [&](std::int64_t k) {
      density[k] = value_norm * (sum_mass * sum[k]);
      set_pressure(k);
    });
    return;
  }
  // WallParams::in_density: the wall particles' mass joins (S-11).
  const double* wall_x = walls_->x.data();
  const double* wall_y = walls_->y.data();
  const double* wall_mass = walls_->mass.data();
  const std::uint32_t* wall_start = walls_->grid.cell_start().data();
  with_shape(model_.kernel.kind(), [&](auto shape) {
    for_each_cell(
        grid, model_.threads, [&](std::uint32_t cell, std::uint32_t k0, std::uint32_t k1) {
          if (walls_->near[cell] == 0) {  // no wall particle in reach
            for (std::uint32_t i = k0; i < k1; ++i) {
              density[i] = value_norm * (sum_mass * sum[i]);
              set_pressure(i);
            }
            return;
          }
          const Stencil stencil = walls_->grid.stencil(cell);
          for (std::uint32_t i = k0; i < k1; ++i) {
            double wall_sum = 0.0;
            for (const StencilSegment& s : stencil) {
              for (std::uint32_t j = wall_start[s.first_cell]; j < wall_start[s.last_cell + 1];
                   ++j) {
                const double dx = (x[i] - wall_x[j]) - s.shift_x;
                const double dy = (y[i] - wall_y[j]) - s.shift_y;
                wall_sum += wall_mass[j] * shape.value(std::sqrt(dx * dx + dy * dy) * inv_h);
              }
            }
            density[i] = value_norm * (sum_mass * sum[i] + wall_sum);
            set_pressure(i);
          }
        });
  });
}

void ForceEvaluator::prepare_density_gradient(const Particles& p, const NeighborGrid& grid,
                                              double* summation) {
  if (!needs_density_gradient()) {
    throw std::logic_error("prepare_density_gradient without Antuono's density diffusion");
  }
  density_gradient(p, grid, summation);
  gradient_prepared_ = true;
}

void ForceEvaluator::density_gradient(const Particles& p, const NeighborGrid& grid,
                                      double* summation) {
  // Antuono et al. (2010): <grad rho>^L_i = L_i sum_j (rho_j - rho_i) grad_i W_ij V_j with
  // L_i = [sum_j V_j (r_j - r_i) (x) grad_i W_ij]^-1 (exact for a linear field), V_j =
  // m_j / rho_j, over the fluid neighbours; zero where the matrix is near singular. Both sums
  // in one pair sweep, each pair once (sweeps::GradientPairs).
  const auto n = static_cast<std::size_t>(grid.cell_start().back());
  density_gradient_x_.resize(n);
  density_gradient_y_.resize(n);
  gradient_scratch_.resize(6 * n);
  double* const base = gradient_scratch_.data();
  auto array = [&](std::size_t k) { return base + k * n; };
  double* volume = array(0);
  double *mxx_sum = array(1), *mxy_sum = array(2), *myy_sum = array(3);
  double *bx_sum = array(4), *by_sum = array(5);
  const int threads = thread_count(model_.threads);
  const double* mass = p.mass.data();
  const double* density = p.density.data();
  const auto count = static_cast<std::int64_t>(n);
  parallel_for(count, threads, kIndexChunk, [&](std::int64_t i) {
    volume[i] = mass[i] / density[i];
    mxx_sum[i] = mxy_sum[i] = myy_sum[i] = bx_sum[i] = by_sum[i] = 0.0;  // the sweep adds
  });
  sweeps::gradient_pairs({.grid = &grid,
                          .threads = threads,
                          .smoothing_length = model_.kernel.smoothing_length(),
                          .x = p.x.data(),
                          .y = p.y.data(),
                          .field = density,
                          .volume = volume,
                          .moment_xx = mxx_sum,
                          .moment_xy = mxy_sum,
                          .moment_yy = myy_sum,
                          .gradient_x = bx_sum,
                          .gradient_y = by_sum,
                          .kernel = model_.kernel.kind(),
                          .mass = summation != nullptr ? mass : nullptr,
                          .summation = summation});
  double* gx = density_gradient_x_.data();
  double* gy = density_gradient_y_.data();
  parallel_for(count, threads, kIndexChunk, [&](std::int64_t i) {
    const double mxx = mxx_sum[i], mxy = mxy_sum[i], myy = myy_sum[i];
    const double bx = bx_sum[i], by = by_sum[i];
    const double det = mxx * myy - mxy * mxy;
    if (!(det > 1e-6 * (mxx * mxx + myy * myy))) {  // near singular: no correction
      gx[i] = gy[i] = 0.0;
      return;
    }
    gx[i] = (myy * bx - mxy * by) / det;
    gy[i] = (mxx * by - mxy * bx) / det;
  });
}

double ForceEvaluator::force_sweep(Particles& p, const NeighborGrid& grid) {
  const ViscosityParams& viscous = model_.viscosity;
  const bool viscosity = viscous.active();
  const sweeps::Viscosity viscous_terms =
      viscous.artificial()
          ? (viscous.laminar() ? sweeps::Viscosity::both : sweeps::Viscosity::artificial)
          : (viscous.laminar() ? sweeps::Viscosity::laminar : sweeps::Viscosity::none);
  const bool continuity = model_.density_method == DensityMethod::continuity;
  const bool diffusion = continuity && model_.diffusion.active();
  const auto n = static_cast<std::int64_t>(grid.cell_start().back());
  if (viscosity || diffusion) heating_.resize(static_cast<std::size_t>(n));
  const std::array<double, 2> hydrostatic = hydrostatic_gradient(model_);
  // Antuono's gradients only for that form: the others' G is zero, and the sweep then has a
  // copy that loads none (ForcePairs::density_gradient_x).
  const bool gradient = needs_density_gradient();
  if (gradient && !gradient_prepared_) density_gradient(p, grid);
  gradient_prepared_ = false;
  const double common_mass = common_mass_;  // of the density sweep, like p/rho^2
  const bool uniform = common_mass > 0.0;
  const int threads = thread_count(model_.threads);
  // D_i's delta h c (Molteni & Colagrossi 2009, eq. 7)
  const double diffusion_c =
      diffusion ? model_.diffusion.delta * model_.kernel.smoothing_length() * model_.sound_speed
                : 0.0;
  if (diffusion) {
    // The pair terms' 1 / rho and 2 C rho (sweeps::ForcePairs::diffusion_density).
    inverse_density_.resize(static_cast<std::size_t>(n));
    diffusion_density_.resize(static_cast<std::size_t>(n));
    double* inverse = inverse_density_.data();
    double* scaled = diffusion_density_.data();
    const double* density = p.density.data();
    const double two_c = 2.0 * diffusion_c;
    parallel_for(n, threads, kIndexChunk, [&](std::int64_t i) {
      inverse[i] = 1.0 / density[i];
      scaled[i] = two_c * density[i];
    });
  }
  double* ax = p.ax.data();
  double* ay = p.ay.data();
  double* density_rate = p.density_rate.data();
  double* heating = heating_.data();
  parallel_for(n, threads, kIndexChunk, [&](std::int64_t k) {
    ax[k] = ay[k] = 0.0;
    if (continuity) density_rate[k] = 0.0;
    if (viscosity && !diffusion) heating[k] = 0.0;  // with diffusion: written after the sweep
  });
  sweeps::force_pairs({.grid = &grid,
                       .threads = threads,
                       .smoothing_length = model_.kernel.smoothing_length(),
                       .eta2 = model_.viscosity.eta2,
                       .alpha_c = model_.viscosity.alpha * model_.sound_speed,
                       .beta = model_.viscosity.beta,
                       .kinematic_viscosity = model_.viscosity.kinematic,
                       .laminar_eta2 = model_.viscosity.laminar_eta2,
                       .x = p.x.data(),
                       .y = p.y.data(),
                       .vx = p.vx.data(),
                       .vy = p.vy.data(),
                       .mass = p.mass.data(),
                       .density = p.density.data(),
                       .p_over_rho2 = pressure_over_rho2_.data(),
                       .ax = ax,
                       .ay = ay,
                       .density_rate = density_rate,
                       .heating = heating,
                       .viscosity = viscous_terms,
                       .continuity = continuity,
                       .uniform = uniform,
                       .kernel = model_.kernel.kind(),
                       .diffusion = diffusion_c,
                       .hydrostatic_x = hydrostatic[0],
                       .hydrostatic_y = hydrostatic[1],
                       .density_gradient_x = gradient ? density_gradient_x_.data() : nullptr,
                       .density_gradient_y = gradient ? density_gradient_y_.data() : nullptr,
                       .inverse_density = diffusion ? inverse_density_.data() : nullptr,
                       .diffusion_density = diffusion ? diffusion_density_.data() : nullptr});
  // One pass after the sweep. With equal masses, the masses left out of the pair terms: m
  // for a, d rho/dt; m^2 for the heating. With diffusion, the whole heating from the rates
  // (the sweep sums none then): per pair the pressure term's power -m_i m_j (P_i + P_j)
  // v_ij . g and the continuity term's internal-energy rate m_i P_i m_j v_ij . g +
  // m_j P_j m_i v_ij . g cancel (P = (p - pb)/rho^2 = du/drho), the viscous terms' power is
  // minus their heating, and the diffusion changes the internal energy at sum_i m_i P_i D_i.
  // So the heating, viscous plus minus that rate, is
  //   -sum_i m_i [P_i d rho_i/dt + v_i . a_i]
  // over the sweep's own rates (before walls and body forces): per particle here, then the
  // sum below. The same quantity as a sum over pairs, without its two sums per pair.
  if (uniform || diffusion) {
    const double m = common_mass, m2 = common_mass * common_mass;
    const double* mass = p.mass.data();
    const double* vx = p.vx.data();
    const double* vy = p.vy.data();
    const double* p_over_rho2 = pressure_over_rho2_.data();
    parallel_for(n, threads, kIndexChunk, [&](std::int64_t k) {
      if (uniform) {
        ax[k] *= m;
        ay[k] *= m;
        if (continuity) density_rate[k] *= m;
        if (viscosity && !diffusion) heating[k] *= m2;
      }
      if (diffusion) {
        const double mk = uniform ? m : mass[k];
        heating[k] = -mk * (p_over_rho2[k] * density_rate[k] + (vx[k] * ax[k] + vy[k] * ay[k]));
      }
    });
  }
  if (!viscosity && !diffusion) return 0.0;
  double rate = 0.0;  // serial, in cell order: deterministic
  for (const double value : heating_)
    rate += value;
  return rate;
}

void ForceEvaluator::extrapolate_walls(const Particles& p, const NeighborGrid& grid) {
  // Adami, Hu & Adams (2012) eq. 27 (METHOD-NEXT.md "Generalised wall boundary"), with the
  // walls at constant velocity (a_w = 0): p_w = [sum_f p_f W_wf + g . sum_f rho_f r_wf W_wf] /
  // sum_f W_wf, r_wf = r_w - r_f; eq. 22-23: v~_w = 2 v_w - sum_f v_f W_wf / sum_f W_wf.
  const Walls& walls = *walls_;
  const std::size_t count = walls.x.size();
  wall_p_over_rho2_.resize(count);
  wall_density_.resize(count);
  wall_ghost_vx_.resize(count);
  wall_ghost_vy_.resize(count);
  wall_volume_.resize(count);
  const Kernel& kernel = model_.kernel;
  const EquationOfStateModel& eos = model_.eos;
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const double gx = model_.gravity_x, gy = model_.gravity_y;
  const double rho0 = model_.rest_density;
  const double pb = eos.background_pressure();
  // A wall under tension: the inverse EOS has no density below p(0) for (S-15), near -p0
  // for (S-16); p_w is held at p(rho0 / 2) or above.
  const double lowest_pressure = eos.pressure(0.5 * rho0);
  const std::uint32_t* start = grid.cell_start().data();
  for_each_cell(
      walls.grid, model_.threads, [&](std::uint32_t cell, std::uint32_t k0, std::uint32_t k1) {
        const Stencil stencil = grid.stencil(cell);  // the fluid's, same cells
        for (std::uint32_t w = k0; w < k1; ++w) {
          const double xw = walls.x[w], yw = walls.y[w];
          double sum_w = 0.0, sum_p = 0.0, sum_rx = 0.0, sum_ry = 0.0;
          double sum_vx = 0.0, sum_vy = 0.0;
          for (const StencilSegment& s : stencil) {
            for (std::uint32_t f = start[s.first_cell]; f < start[s.last_cell + 1]; ++f) {
              const double dx = (xw - p.x[f]) - s.shift_x, dy = (yw - p.y[f]) - s.shift_y;
              const double r2 = dx * dx + dy * dy;
              if (r2 >= support2) continue;
              const double wf = kernel.value(std::sqrt(r2));
              sum_w += wf;
              sum_p += p.pressure[f] * wf;
              sum_rx += p.density[f] * dx * wf;
              sum_ry += p.density[f] * dy * wf;
              sum_vx += p.vx[f] * wf;
              sum_vy += p.vy[f] * wf;
            }
          }
          double pressure = eos.pressure(rho0);  // no fluid near: never felt
          double ghost_vx = walls.vx[w], ghost_vy = walls.vy[w];
          if (sum_w > 0.0) {
            pressure = std::max(lowest_pressure, (sum_p + gx * sum_rx + gy * sum_ry) / sum_w);
            if (walls.no_slip[w] != 0) {
              ghost_vx = 2.0 * walls.vx[w] - sum_vx / sum_w;
              ghost_vy = 2.0 * walls.vy[w] - sum_vy / sum_w;
            }
          }
          const double density = eos.density(pressure);  // Adami et al. eq. 28
          wall_density_[w] = density;
          wall_volume_[w] = walls.mass[w] / density;
          wall_p_over_rho2_[w] = (pressure - pb) / (density * density);
          wall_ghost_vx_[w] = ghost_vx;
          wall_ghost_vy_[w] = ghost_vy;
        }
      });
}

double ForceEvaluator::generalised_wall_sweep(Particles& p, const NeighborGrid& grid) {
  extrapolate_walls(p, grid);
  const Walls& walls = *walls_;
  const auto n = static_cast<std::int64_t>(grid.cell_start().back());
  wall_heating_.assign(static_cast<std::size_t>(n), 0.0);
  const Kernel& kernel = model_.kernel;
  const double h = kernel.smoothing_length();
  const double support2 = kernel.support_radius() * kernel.support_radius();
  const ViscosityParams& viscous = model_.viscosity;
  const bool artificial = viscous.artificial(), laminar = viscous.laminar();
  const double alpha_c = viscous.alpha * model_.sound_speed, beta = viscous.beta;
  const double eta2_h2 = viscous.eta2 * h * h;
  const double nu = viscous.kinematic, laminar_guard = viscous.laminar_eta2 * h * h;
  const bool continuity = model_.density_method == DensityMethod::continuity;
  const std::uint32_t* wall_start = walls.grid.cell_start().data();
  for_each_cell(grid, model_.threads, [&](std::uint32_t cell, std::uint32_t k0, std::uint32_t k1) {
    if (walls.near[cell] == 0) return;  // no wall particle in reach (heating stays 0)
    const Stencil stencil = walls.grid.stencil(cell);
    for (std::uint32_t i = k0; i < k1; ++i) {
      const double xi = p.x[i], yi = p.y[i], vxi = p.vx[i], vyi = p.vy[i];
      const double rhoi = p.density[i], pi_over_rho2 = pressure_over_rho2_[i];
      double sum_ax = 0.0, sum_ay = 0.0, rate = 0.0, rate_for_energy = 0.0;
      for (const StencilSegment& s : stencil) {
        for (std::uint32_t w = wall_start[s.first_cell]; w < wall_start[s.last_cell + 1]; ++w) {
          const double dx = (xi - walls.x[w]) - s.shift_x, dy = (yi - walls.y[w]) - s.shift_y;
          const double r2 = dx * dx + dy * dy;
          if (r2 >= support2) continue;
          const double f = kernel.gradient_factor(std::sqrt(r2));  // grad_i W_iw = f r_iw
          const double mw = walls.mass[w];
          // The momentum equation's pressure term (METHOD.md "Momentum") with the wall's
          // extrapolated P_w = (p_w - pb) / rho_w^2.
          double term = pi_over_rho2 + wall_p_over_rho2_[w];
          // (S-3): the wall's mass moving at its own velocity; summation density (S-11)
          // changes by v_i . grad W as the wall particles stay in place.
          const double cvx = vxi - (continuity ? walls.vx[w] : 0.0);
          const double cvy = vyi - (continuity ? walls.vy[w] : 0.0);
          const double v_grad = f * (cvx * dx + cvy * dy);
          rate_for_energy += mw * v_grad;
          if (continuity) rate += mw * v_grad;
          if (walls.no_slip[w] != 0) {
            // The viscous terms against the wall's velocity v~_w (Adami et al. eq. 23).
            const double rhow = wall_density_[w];
            const double dvx = vxi - wall_ghost_vx_[w], dvy = vyi - wall_ghost_vy_[w];
            if (artificial) {
              // (S-20, S-21) for approaching pairs.
              const double mu = h * std::min(dvx * dx + dvy * dy, 0.0) / (r2 + eta2_h2);
              term += (-alpha_c * mu + beta * mu * mu) / (0.5 * (rhoi + rhow));
            }
            if (laminar) {
              // Morris, Fox & Zhu (1997) eq. 8 with mu = rho nu, as in the fluid sweep.
              const double k =
                  nu * (rhoi + rhow) * (f * r2) / ((rhoi * rhow) * (r2 + laminar_guard));
              sum_ax += mw * k * dvx;
              sum_ay += mw * k * dvy;
            }
          }
          sum_ax -= mw * term * f * dx;
          sum_ay -= mw * term * f * dy;
        }
      }
      p.ax[i] += sum_ax;
      p.ay[i] += sum_ay;
      if (continuity) p.density_rate[i] += rate;
      // The power of the walls on particle i's kinetic and internal energy,
      // m_i [v_i . a_i^wall + P_i (d rho_i/dt)^wall]: heating is its negative.
      wall_heating_[static_cast<std::size_t>(i)] =
          -p.mass[i] * (vxi * sum_ax + vyi * sum_ay + pi_over_rho2 * rate_for_energy);
    }
  });
  double heating = 0.0;  // serial, in cell order: deterministic
  for (const double value : wall_heating_)
    heating += value;
  return heating;
}

double ForceEvaluator::external_sweep(Particles& p, const NeighborGrid& grid) {
  const double gx = model_.gravity_x, gy = model_.gravity_y;
  const auto n = static_cast<std::int64_t>(grid.cell_start().back());
  double* ax = p.ax.data();
  double* ay = p.ay.data();
  double heating = 0.0;
  if (walls_ && walls_->grid.cell_count() != grid.cell_count()) {
    throw std::logic_error("wall grid and fluid grid differ");
  }
  if (walls_ && model_.walls.generalised()) {
    heating = generalised_wall_sweep(p, grid);
  } else if (walls_) {
    const WallForceLaw law(model_.walls);
    const bool in_density = model_.walls.in_density;
    const bool continuity = model_.density_method == DensityMethod::continuity;
    const double h = model_.kernel.smoothing_length();
    const double inv_h = 1.0 / h;
    const double gradient_norm = model_.kernel.sigma() / (h * h * h);
    const KernelKind kind = model_.kernel.kind();
    auto gradient_factor = [&](double r) {  // the kernel's F(r), as in the pair sweeps
      return with_shape(kind, [&](auto shape) {
        return shape.gradient_factor(r, r * inv_h, gradient_norm, inv_h);
      });
    };
    const auto& wall_start = walls_->grid.cell_start();
    const double* wx = walls_->x.data();
    const double* wy = walls_->y.data();
    const double* wm = walls_->mass.data();
    for_each_cell(grid, model_.threads,
                  [&](std::uint32_t cell, std::uint32_t k0, std::uint32_t k1) {
                    const Stencil stencil = walls_->grid.stencil(cell);
                    for (std::uint32_t i = k0; i < k1; ++i) {
                      const double xi = p.x[i], yi = p.y[i];
                      double sum_ax = 0.0, sum_ay = 0.0;  // the wall force per unit mass
                      double grad_x = 0.0, grad_y = 0.0;  // sum_w m_w grad_i W_iw (in_density)
                      for (const StencilSegment& s : stencil) {
                        for (std::uint32_t j = wall_start[s.first_cell];
                             j < wall_start[s.last_cell + 1]; ++j) {
                          const double dx = (xi - wx[j]) - s.shift_x, dy = (yi - wy[j]) - s.shift_y;
                          const double r2 = dx * dx + dy * dy;
                          // (S-22), Monaghan (1994): D [(r0/r)^p1 - (r0/r)^p2] r_vec / r^2 for r <
                          // r0.
                          const double factor = law.acceleration_factor(r2);
                          sum_ax += factor * dx;
                          sum_ay += factor * dy;
                          if (in_density) {
                            const double r = std::sqrt(r2);
                            const double f = gradient_factor(r);
                            grad_x += wm[j] * f * dx;
                            grad_y += wm[j] * f * dy;
                          }
                        }
                      }
                      if (in_density) {
                        // Wall particles in the density: the momentum equation's pressure term with
                        // p_w/rho_w^2 = 0 (a wall has no EOS), so that d/dt sum m u balances it.
                        sum_ax -= pressure_over_rho2_[i] * grad_x;
                        sum_ay -= pressure_over_rho2_[i] * grad_y;
                        // (S-3) with v_w = 0: d rho_i/dt += sum_w m_w v_i . grad_i W_iw.
                        if (continuity) p.density_rate[i] += p.vx[i] * grad_x + p.vy[i] * grad_y;
                      }
                      ax[i] += sum_ax;
                      ay[i] += sum_ay;
                    }
                  });
  }
  if (gx != 0.0 || gy != 0.0) {
    // METHOD.md "Momentum": + g.
    parallel_for(n, thread_count(model_.threads), kIndexChunk, [&](std::int64_t k) {
      ax[k] += gx;
      ay[k] += gy;
    });
    // Along a periodic axis g has no potential: its power sum_i m_i g . v_i is counted as
    // (negative) heating instead (FluidParams::gravity_x). Serial, in cell order.
    const double px = model_.domain.periodic_x ? gx : 0.0;
    const double py = model_.domain.periodic_y ? gy : 0.0;
    if (px != 0.0 || py != 0.0) {
      for (std::int64_t k = 0; k < n; ++k)
        heating -= p.mass[k] * (px * p.vx[k] + py * p.vy[k]);
    }
  }
  return heating;
}

double ForceEvaluator::evaluate(Particles& particles, const NeighborGrid& grid) {
  density_sweep(particles, grid);
  double heating_rate = force_sweep(particles, grid);
  if (walls_ || model_.gravity_x != 0.0 || model_.gravity_y != 0.0) {
    heating_rate += external_sweep(particles, grid);
  }
  return heating_rate;
}

namespace sweeps {

bool available(Isa isa) {
  switch (isa) {
    case Isa::baseline:
      return true;
    case Isa::avx2:
#ifdef SPH_AVX2_SWEEPS
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
    case Isa::avx512:
#ifdef SPH_AVX512_SWEEPS
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq");
#else
      return false;
#endif
  }
  return false;
}

const char* name(Isa isa) {
  switch (isa) {
    case Isa::avx2:
      return "avx2";
    case Isa::avx512:
      return "avx512";
    case Isa::baseline:
      break;
  }
  return "baseline";
}

Isa best_isa() {
  static const Isa best = available(Isa::avx512) ? Isa::avx512
                          : available(Isa::avx2) ? Isa::avx2
                                                 : Isa::baseline;
  return best;
}

namespace {
void require(Isa isa) {
  if (!available(isa)) throw std::invalid_argument("pair sweeps: instruction set not available");
}
}  // namespace

void density_pairs(const DensityPairs& in, Isa isa) {
  require(isa);
#ifdef SPH_AVX512_SWEEPS
  if (isa == Isa::avx512) return avx512::density_pairs(in);
#endif
#ifdef SPH_AVX2_SWEEPS
  if (isa == Isa::avx2) return avx2::density_pairs(in);
#endif
  baseline::density_pairs(in);
}

void force_pairs(const ForcePairs& in, Isa isa) {
  require(isa);
#ifdef SPH_AVX512_SWEEPS
  if (isa == Isa::avx512) return avx512::force_pairs(in);
#endif
#ifdef SPH_AVX2_SWEEPS
  if (isa == Isa::avx2) return avx2::force_pairs(in);
#endif
  baseline::force_pairs(in);
}

void shift_pairs(const ShiftPairs& in, Isa isa) {
  require(isa);
#ifdef SPH_AVX512_SWEEPS
  if (isa == Isa::avx512) return avx512::shift_pairs(in);
#endif
#ifdef SPH_AVX2_SWEEPS
  if (isa == Isa::avx2) return avx2::shift_pairs(in);
#endif
  baseline::shift_pairs(in);
}

void gradient_pairs(const GradientPairs& in, Isa isa) {
  require(isa);
#ifdef SPH_AVX512_SWEEPS
  if (isa == Isa::avx512) return avx512::gradient_pairs(in);
#endif
#ifdef SPH_AVX2_SWEEPS
  if (isa == Isa::avx2) return avx2::gradient_pairs(in);
#endif
  baseline::gradient_pairs(in);
}

}  // namespace sweeps

}  // namespace sph

#include "forces.hpp"

#include <algorithm>
#include <cmath>
// GCC 12's AVX-512 intrinsics (reached through stdx::reduce with -march=native) trip a
// false -Wmaybe-uninitialized inside the compiler's own header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <experimental/simd>
#pragma GCC diagnostic pop
#include <stdexcept>
#include <type_traits>

#include "parallel.hpp"
#include "walls.hpp"

namespace sph {

namespace {

/// Runs body(cell, k_begin, k_end) for every cell, split statically over threads. Each
/// body writes only the entries of the particles in its cell.
template <class Body>
void for_each_cell(const NeighborGrid& grid, int threads, Body&& body) {
  const auto& start = grid.cell_start();
  const std::int64_t cells = grid.cell_count();
#pragma omp parallel for schedule(static) num_threads(thread_count(threads))
  for (std::int64_t c = 0; c < cells; ++c) {
    const auto cell = static_cast<std::uint32_t>(c);
    body(cell, start[cell], start[cell + 1]);
  }
}

/// Runs body(cell) for every cell, row by row in the grid's row groups (NeighborGrid::
/// row_groups): the rows of one group on all threads at once (their forward stencils
/// write disjoint rows), the groups one after another, and the cells of a row in order.
/// So each particle's entries receive the same additions in the same order for any
/// number of threads.
/// body(cell, forward stencil of cell) is called for every cell; the stencil is computed
/// at a row's ends and advanced by one cell elsewhere (NeighborGrid::stencil_advances).
/// Each thread calls its own copy of `body`: a body that captures its pointers and
/// constants by value then holds them in registers, rather than reloading them through
/// references at every pair.
template <class Body>
void for_each_cell_forward(const NeighborGrid& grid, int threads, const Body& body) {
  const int cells_x = grid.cells_x();
#pragma omp parallel num_threads(thread_count(threads))
  {
    Body local = body;
    for (const std::vector<int>& rows : grid.row_groups()) {
      const auto count = static_cast<std::int64_t>(rows.size());
#pragma omp for schedule(static)
      for (std::int64_t k = 0; k < count; ++k) {
        const int cy = rows[static_cast<std::size_t>(k)];
        Stencil stencil;
        for (int cx = 0; cx < cells_x; ++cx) {
          const auto cell = static_cast<std::uint32_t>(cy * cells_x + cx);
          if (cx > 0 && grid.stencil_advances(cx)) {
            stencil.advance();
          } else {
            stencil = grid.forward_stencil(cell);
          }
          local(cell, stencil);
        }
      }
    }
  }
}

/// Calls pair_loop(j0, j1, shift_x, shift_y) for the forward neighbours j of particle i
/// in `cell` (NeighborGrid::forward_stencil): the first segment, which begins with the
/// cell itself, from i + 1, so each pair comes once.
template <class PairLoop>
[[gnu::always_inline]] inline void for_each_forward_segment(const Stencil& stencil,
                                                            const std::uint32_t* start,
                                                            std::uint32_t i, PairLoop&& pair_loop) {
  bool first = true;
  for (const StencilSegment& s : stencil) {
    const std::uint32_t j0 = first ? i + 1 : start[s.first_cell];
    first = false;
    pair_loop(j0, start[s.last_cell + 1], s.shift_x, s.shift_y);
  }
}

// The pair loops run on SIMD vectors of Lanes::size() neighbours (std::experimental::simd,
// libstdc++'s Parallelism TS 2: 2 lanes on baseline x86-64, 4 or 8 with -march=native), the
// rest of a segment one by one; one body, written once for T = Lanes and T = double. The
// lanes are summed in a fixed order, so results do not depend on the thread count (they do
// depend on the lane count, i.e. on the build's target).
namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;
constexpr std::uint32_t kLanes = static_cast<std::uint32_t>(Lanes::size());

[[gnu::always_inline]] inline double sqrt_of(double a) {
  return std::sqrt(a);
}
[[gnu::always_inline]] inline Lanes sqrt_of(const Lanes& a) {
  return stdx::sqrt(a);
}
[[gnu::always_inline]] inline double max_of(double a, double b) {
  return std::max(a, b);
}
[[gnu::always_inline]] inline Lanes max_of(const Lanes& a, const Lanes& b) {
  return stdx::max(a, b);
}
[[gnu::always_inline]] inline double min_of(double a, double b) {
  return std::min(a, b);
}
[[gnu::always_inline]] inline Lanes min_of(const Lanes& a, const Lanes& b) {
  return stdx::min(a, b);
}
[[gnu::always_inline]] inline double sum_of(double a) {
  return a;
}
[[gnu::always_inline]] inline double sum_of(const Lanes& a) {
  return stdx::reduce(a);  // a fixed order for a given lane count
}
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
  if constexpr (std::is_same_v<T, double>) {
    return *p;
  } else {
    return T(p, stdx::element_aligned);
  }
}
[[gnu::always_inline]] inline void store(double* p, double v) {
  *p = v;
}
[[gnu::always_inline]] inline void store(double* p, const Lanes& v) {
  v.copy_to(p, stdx::element_aligned);
}

/// True when no lane of r2 is inside the kernel's support (r2 >= skip_r2): the whole
/// block adds exactly zero and may be skipped. skip_r2 is (2h)^2 with a relative margin of
/// 1e-12, so a skipped pair has q > 2 beyond rounding and the skip changes no bit of a sum.
[[gnu::always_inline]] inline bool outside_support(double r2, double skip_r2) {
  return r2 >= skip_r2;
}
[[gnu::always_inline]] inline bool outside_support(const Lanes& r2, double skip_r2) {
  return stdx::all_of(r2 >= Lanes(skip_r2));
}

/// body(j, T{}) over [j0, j1): blocks of kLanes neighbours from j with T = Lanes, then the
/// remaining ones with T = double.
template <class Body>
[[gnu::always_inline]] inline void for_each_block(std::uint32_t j0, std::uint32_t j1, Body&& body) {
  std::uint32_t j = j0;
  for (; j < j1 && j1 - j >= kLanes; j += kLanes)
    body(j, Lanes{});
  for (; j < j1; ++j)
    body(j, 0.0);
}

/// The vector part of a pair loop's sums for T = Lanes, the scalar part for T = double.
template <class T, class Vector, class Scalar>
[[gnu::always_inline]] inline auto& part_of(Vector& vector_part, Scalar& scalar_part) {
  if constexpr (std::is_same_v<T, double>) {
    return scalar_part;
  } else {
    return vector_part;
  }
}

/// The common mass of particles [0, n) when they all have the same (the lattice scenes'
/// case), else 0. The sweeps then sum the pair terms without the masses and multiply once
/// per particle: m sum_j W_ij instead of sum_j m W_ij (the same sum up to rounding).
double uniform_mass(const double* mass, std::int64_t n, int threads) {
  if (n == 0) return 0.0;
  bool equal = true;
#pragma omp parallel for reduction(&& : equal) schedule(static) num_threads(thread_count(threads))
  for (std::int64_t k = 1; k < n; ++k)
    equal = equal && mass[k] == mass[0];
  return equal ? mass[0] : 0.0;
}

/// The mass of j in a pair term: 1 when all are equal (kUniform; multiplied in afterwards).
template <bool kUniform, class T>
[[gnu::always_inline]] inline T mass_of(const double* mass) {
  if constexpr (kUniform) {
    return T(1.0);
  } else {
    return load<T>(mass);
  }
}

/// Per-particle sums of a pair loop, one set per type (the SIMD and the scalar part).
template <class T>
struct PairSums {
  T ax = T(0.0), ay = T(0.0), rate = T(0.0), heat = T(0.0);
};

/// Branch-free cubic spline pieces (METHOD.md "Kernel"): with t = max(2 - q, 0) and
/// s = max(1 - q, 0), f(q) = t^3/4 - s^3 and f'(q) = -3 t^2/4 + 3 s^2 on all of q >= 0,
/// zero beyond the support. Equal to the piecewise forms of kernel.hpp.
template <class T>
[[gnu::always_inline]] inline T spline_value(T q) {
  const T t = max_of(T(2.0) - q, T(0.0)), s = max_of(T(1.0) - q, T(0.0));
  return 0.25 * t * t * t - s * s * s;
}
template <class T>
[[gnu::always_inline]] inline T spline_derivative(T q) {
  const T t = max_of(T(2.0) - q, T(0.0)), s = max_of(T(1.0) - q, T(0.0));
  return -0.75 * t * t + 3.0 * s * s;
}

/// The pair sweep of the momentum equation, each pair once: for i < j (in the forward
/// stencil) with g = grad_i W_ij and T = P_i + P_j (+ Pi_ij), P = (p - pb)/rho^2,
///   a_i -= m_j T g,  a_j += m_i T g       (Monaghan 1992 eq. 3.3; grad_j W_ji = -g),
/// which conserves momentum pair by pair, and for continuity density (S-3)
///   d rho_i/dt += m_j v_ij . g,  d rho_j/dt += m_i v_ij . g   (v_ji . grad_j W_ji = v_ij . g).
template <bool kViscosity, bool kContinuity, bool kUniform>
void force_sweep_impl(const NeighborGrid& grid, const ForceModel& model, const double* x,
                      const double* y, const double* vx, const double* vy, const double* mass,
                      const double* density, const double* p_over_rho2, double* __restrict ax,
                      double* __restrict ay, double* __restrict density_rate,
                      double* __restrict heating, double common_mass) {
  const double h = model.kernel.smoothing_length();
  const double inv_h = 1.0 / h;
  // grad_i W_ij = F(r) (r_i - r_j), F = sigma/h^3 f'(q) / r (METHOD.md "Kernel").
  const double gradient_norm = CubicSpline::kSigma / (h * h * h);
  const double skip_r2 = 4.0 * h * h * (1.0 + 1e-12);  // outside_support()
  const double eta2_h2 = model.viscosity.eta2 * h * h;
  const double alpha_c = model.viscosity.alpha * model.sound_speed;
  const double beta = model.viscosity.beta;
  const std::uint32_t* start = grid.cell_start().data();
  const auto n = static_cast<std::int64_t>(grid.cell_start().back());

#pragma omp parallel for schedule(static) num_threads(thread_count(model.threads))
  for (std::int64_t k = 0; k < n; ++k) {
    ax[k] = ay[k] = 0.0;
    if constexpr (kContinuity) density_rate[k] = 0.0;
    if constexpr (kViscosity) heating[k] = 0.0;
  }

  for_each_cell_forward(
      grid, model.threads,
      [=](std::uint32_t cell, const Stencil& stencil) __attribute__((always_inline)) {
        for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
          const double xi = x[i], yi = y[i], mi = kUniform ? 1.0 : mass[i];
          const double pi_over_rho2 = p_over_rho2[i];
          [[maybe_unused]] const double vxi = kViscosity || kContinuity ? vx[i] : 0.0;
          [[maybe_unused]] const double vyi = kViscosity || kContinuity ? vy[i] : 0.0;
          [[maybe_unused]] const double rhoi = kViscosity ? density[i] : 0.0;
          PairSums<Lanes> vector_sums;
          PairSums<double> scalar_sums;
          for_each_forward_segment(
              stencil, start, i, [&](std::uint32_t j0, std::uint32_t j1, double sx, double sy) {
                for_each_block(j0, j1, [&](std::uint32_t j, auto lanes) {
                  using T = decltype(lanes);
                  PairSums<T>& sums = part_of<T>(vector_sums, scalar_sums);
                  const T dx = (xi - load<T>(x + j)) - sx, dy = (yi - load<T>(y + j)) - sy;
                  const T r2 = dx * dx + dy * dy;
                  if (outside_support(r2, skip_r2)) return;
                  const T r = sqrt_of(r2);
                  // r = 0 only for coincident particles: f'(0) = 0, so F = 0 there.
                  const T f = gradient_norm * spline_derivative(r * inv_h) / max_of(r, T(1e-300));
                  const T mj = mass_of<kUniform, T>(mass + j);
                  T term = pi_over_rho2 + load<T>(p_over_rho2 + j);
                  if constexpr (kViscosity || kContinuity) {
                    const T dvx = vxi - load<T>(vx + j), dvy = vyi - load<T>(vy + j);
                    const T v_dot_r = dvx * dx + dvy * dy;
                    const T v_dot_grad = f * v_dot_r;
                    if constexpr (kViscosity) {
                      // (S-20, S-21), Monaghan (1992): Pi_ij only for approaching pairs
                      // (min(v.r, 0) makes mu, and so Pi, zero for receding ones).
                      const T mu = h * min_of(v_dot_r, T(0.0)) / (r2 + eta2_h2);
                      const T viscous =
                          (-alpha_c * mu + beta * mu * mu) / (0.5 * (rhoi + load<T>(density + j)));
                      term += viscous;  // erratum 2: Pi_ij is added outside c^2/gamma
                      sums.heat += mj * viscous * v_dot_grad;
                    }
                    if constexpr (kContinuity) {
                      sums.rate += mj * v_dot_grad;  // (S-3)
                      store(density_rate + j, load<T>(density_rate + j) + mi * v_dot_grad);
                    }
                  }
                  const T tgx = term * f * dx, tgy = term * f * dy;
                  sums.ax -= mj * tgx;
                  sums.ay -= mj * tgy;
                  store(ax + j, load<T>(ax + j) + mi * tgx);
                  store(ay + j, load<T>(ay + j) + mi * tgy);
                });
              });
          ax[i] += sum_of(vector_sums.ax) + scalar_sums.ax;
          ay[i] += sum_of(vector_sums.ay) + scalar_sums.ay;
          if constexpr (kContinuity) density_rate[i] += sum_of(vector_sums.rate) + scalar_sums.rate;
          // Each pair once: sum_i m_i sum_(j forward) m_j Pi_ij v_ij . g is the whole
          // (1/2) sum_i sum_j m_i m_j Pi_ij v_ij . grad_i W_ij.
          [[maybe_unused]] const double sum_heat = sum_of(vector_sums.heat) + scalar_sums.heat;
          if constexpr (kViscosity) heating[i] = mi * sum_heat;
        }
      });
  if constexpr (kUniform) {
    // The masses left out of the pair terms: m for a, d rho/dt; m^2 for the heating.
    const double m = common_mass, m2 = common_mass * common_mass;
#pragma omp parallel for schedule(static) num_threads(thread_count(model.threads))
    for (std::int64_t k = 0; k < n; ++k) {
      ax[k] *= m;
      ay[k] *= m;
      if constexpr (kContinuity) density_rate[k] *= m;
      if constexpr (kViscosity) heating[k] *= m2;
    }
  }
}

}  // namespace

/// The fixed wall particles in the cell order of their own grid.
struct ForceEvaluator::Walls {
  NeighborGrid grid;
  std::vector<double> x, y, mass;
};

void ForceEvaluator::set_walls(const double* x, const double* y, const double* mass,
                               std::size_t n) {
  if (n == 0) {
    walls_.reset();
    return;
  }
  auto walls = std::make_shared<Walls>(
      Walls{NeighborGrid(model_.domain, model_.kernel.support_radius()), {}, {}, {}});
  walls->grid.build(x, y, n);
  for (const std::uint32_t k : walls->grid.sorted()) {
    walls->x.push_back(x[k]);
    walls->y.push_back(y[k]);
    walls->mass.push_back(mass[k]);
  }
  walls_ = std::move(walls);
}

double ForceEvaluator::wall_energy(const Particles& p, std::size_t fluid_count) const {
  if (!walls_) return 0.0;
  const WallForceLaw law(model_.walls);
  const NeighborGrid& grid = walls_->grid;
  const auto& start = grid.cell_start();
  const double* wx = walls_->x.data();
  const double* wy = walls_->y.data();
  std::vector<double> energy(fluid_count, 0.0);
  const auto n = static_cast<std::int64_t>(fluid_count);
#pragma omp parallel for schedule(static) num_threads(thread_count(model_.threads))
  for (std::int64_t i = 0; i < n; ++i) {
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
  }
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
#pragma omp parallel for schedule(static) num_threads(thread_count(model_.threads))
    for (std::int64_t k = 0; k < n; ++k)
      set_pressure(k);
    return;
  }
  // (S-11) rho_i = sum_j m_j W_ij, each pair once: W_ij = W_ji adds m_j W to rho_i and
  // m_i W to rho_j. Summed as sum m f(q) (f(0) = 1: the self term m_i), then times sigma/h^2.
  const double h = model_.kernel.smoothing_length();
  const double inv_h = 1.0 / h;
  const double value_norm = CubicSpline::kSigma / (h * h);
  const double skip_r2 = 4.0 * h * h * (1.0 + 1e-12);  // outside_support()
  const double* x = p.x.data();
  const double* y = p.y.data();
  double* __restrict sum = density;
  const std::uint32_t* start = grid.cell_start().data();
  const double common_mass = common_mass_;
  auto pair_sweep = [&](auto uniform) {
    constexpr bool kUniform = decltype(uniform)::value;
#pragma omp parallel for schedule(static) num_threads(thread_count(model_.threads))
    for (std::int64_t k = 0; k < n; ++k)
      sum[k] = kUniform ? 1.0 : mass[k];
    for_each_cell_forward(
        grid, model_.threads,
        [=](std::uint32_t cell, const Stencil& stencil) __attribute__((always_inline)) {
          for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
            const double xi = x[i], yi = y[i], mi = kUniform ? 1.0 : mass[i];
            Lanes vector_sum(0.0);
            double scalar_sum = 0.0;
            for_each_forward_segment(
                stencil, start, i, [&](std::uint32_t j0, std::uint32_t j1, double sx, double sy) {
                  for_each_block(j0, j1, [&](std::uint32_t j, auto lanes) {
                    using T = decltype(lanes);
                    const T dx = (xi - load<T>(x + j)) - sx, dy = (yi - load<T>(y + j)) - sy;
                    const T r2 = dx * dx + dy * dy;
                    if (outside_support(r2, skip_r2)) return;
                    const T w = spline_value(sqrt_of(r2) * inv_h);
                    part_of<T>(vector_sum, scalar_sum) += mass_of<kUniform, T>(mass + j) * w;
                    store(sum + j, load<T>(sum + j) + mi * w);
                  });
                });
            sum[i] += sum_of(vector_sum) + scalar_sum;
          }
        });
  };
  if (common_mass > 0.0) {
    pair_sweep(std::true_type{});
  } else {
    pair_sweep(std::false_type{});
  }
  // sum[k] is sum_j m_j f(q_ij), or sum_j f(q_ij) when the masses are all common_mass.
  const double sum_mass = common_mass > 0.0 ? common_mass : 1.0;

  const bool wall_density = walls_ && model_.walls.in_density;
  if (!wall_density) {
#pragma omp parallel for schedule(static) num_threads(thread_count(model_.threads))
    for (std::int64_t k = 0; k < n; ++k) {
      density[k] = value_norm * (sum_mass * sum[k]);
      set_pressure(k);
    }
    return;
  }
  // WallParams::in_density: the wall particles' mass joins (S-11).
  const double* wall_x = walls_->x.data();
  const double* wall_y = walls_->y.data();
  const double* wall_mass = walls_->mass.data();
  const std::uint32_t* wall_start = walls_->grid.cell_start().data();
  for_each_cell(grid, model_.threads, [&](std::uint32_t cell, std::uint32_t k0, std::uint32_t k1) {
    const Stencil stencil = walls_->grid.stencil(cell);
    for (std::uint32_t i = k0; i < k1; ++i) {
      double wall_sum = 0.0;
      for (const StencilSegment& s : stencil) {
        for (std::uint32_t j = wall_start[s.first_cell]; j < wall_start[s.last_cell + 1]; ++j) {
          const double dx = (x[i] - wall_x[j]) - s.shift_x, dy = (y[i] - wall_y[j]) - s.shift_y;
          wall_sum += wall_mass[j] * spline_value(std::sqrt(dx * dx + dy * dy) * inv_h);
        }
      }
      density[i] = value_norm * (sum_mass * sum[i] + wall_sum);
      set_pressure(i);
    }
  });
}

double ForceEvaluator::force_sweep(Particles& p, const NeighborGrid& grid) {
  const bool viscosity = model_.viscosity.active();
  const bool continuity = model_.density_method == DensityMethod::continuity;
  if (viscosity) heating_.resize(grid.cell_start().back());
  const double common_mass = common_mass_;  // of the density sweep, like p/rho^2
  auto run = [&](auto viscous, auto continuous) {
    auto sweep = [&](auto uniform) {
      force_sweep_impl<decltype(viscous)::value, decltype(continuous)::value,
                       decltype(uniform)::value>(
          grid, model_, p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), p.mass.data(),
          p.density.data(), pressure_over_rho2_.data(), p.ax.data(), p.ay.data(),
          p.density_rate.data(), heating_.data(), common_mass);
    };
    if (common_mass > 0.0) {
      sweep(std::true_type{});
    } else {
      sweep(std::false_type{});
    }
  };
  using yes = std::true_type;
  using no = std::false_type;
  if (viscosity && continuity) run(yes{}, yes{});
  if (viscosity && !continuity) run(yes{}, no{});
  if (!viscosity && continuity) run(no{}, yes{});
  if (!viscosity && !continuity) run(no{}, no{});
  if (!viscosity) return 0.0;
  double rate = 0.0;  // serial, in cell order: deterministic
  for (const double value : heating_)
    rate += value;
  return rate;
}

void ForceEvaluator::external_sweep(Particles& p, const NeighborGrid& grid) {
  const double gx = model_.gravity_x, gy = model_.gravity_y;
  const auto n = static_cast<std::int64_t>(grid.cell_start().back());
  double* ax = p.ax.data();
  double* ay = p.ay.data();
  if (walls_) {
    if (walls_->grid.cell_count() != grid.cell_count()) {
      throw std::logic_error("wall grid and fluid grid differ");
    }
    const WallForceLaw law(model_.walls);
    const bool in_density = model_.walls.in_density;
    const bool continuity = model_.density_method == DensityMethod::continuity;
    const double h = model_.kernel.smoothing_length();
    const double inv_h = 1.0 / h;
    const double gradient_norm = CubicSpline::kSigma / (h * h * h);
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
                            const double f =
                                gradient_norm * spline_derivative(r * inv_h) / std::max(r, 1e-300);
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
#pragma omp parallel for schedule(static) num_threads(thread_count(model_.threads))
    for (std::int64_t k = 0; k < n; ++k) {
      ax[k] += gx;
      ay[k] += gy;
    }
  }
}

double ForceEvaluator::evaluate(Particles& particles, const NeighborGrid& grid) {
  density_sweep(particles, grid);
  const double heating_rate = force_sweep(particles, grid);
  if (walls_ || model_.gravity_x != 0.0 || model_.gravity_y != 0.0) {
    external_sweep(particles, grid);
  }
  return heating_rate;
}

}  // namespace sph

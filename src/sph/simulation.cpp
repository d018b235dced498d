#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "forces.hpp"
#include "neighbor_grid.hpp"
#include "pair_sweeps.hpp"
#include "shifting.hpp"
#include "walls.hpp"

#include "parallel.hpp"

namespace sph {

namespace {

/// Runs body(i) for every i in [0, n), in chunks shared out dynamically over `threads` (>= 1:
/// the run's count, threads_for(); parallel.hpp's kIndexChunk). For element-wise updates,
/// whose result depends on neither the number of threads nor the schedule.
template <class Body>
void for_each_index(std::size_t n, int threads, Body&& body) {
  const auto count = static_cast<std::int64_t>(n);
  parallel_for(count, threads, kIndexChunk,
               [&](std::int64_t i) { body(static_cast<std::size_t>(i)); });
}

/// The thread count of every parallel loop of a run of `n` particles (walls included):
/// the requested count, capped at one thread per SimulationParams::min_particles_per_thread.
int threads_for(const SimulationParams& p, std::size_t n) {
  const auto per_thread = static_cast<std::size_t>(std::max(p.min_particles_per_thread, 1));
  const auto most = static_cast<int>(std::min<std::size_t>(n / per_thread, 1 << 16));
  return std::clamp(thread_count(p.threads), 1, std::max(most, 1));
}

/// A state to restore must be one the core could have produced: every array of the same
/// length, ids a permutation, known kinds, finite fields.
void check_state(const SimulationState& s) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("inconsistent simulation state: " + what);
  };
  const Particles& q = s.particles;
  const std::size_t n = q.size();
  for_each_particle_field([&](const auto& field) {
    const auto& values = q.*field.member;
    if (values.size() != n) fail("particle arrays of different lengths");
    if constexpr (std::is_same_v<typename std::decay_t<decltype(field)>::Element, double>) {
      if (!std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); })) {
        fail(std::string("non-finite particle field ") + field.name);
      }
    }
  });
  std::vector<bool> seen(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (q.id[i] >= n || seen[q.id[i]]) fail("particle ids are not a permutation");
    seen[q.id[i]] = true;
    if (q.kind[i] != ParticleKind::fluid && q.kind[i] != ParticleKind::wall) {
      fail("unknown particle kind");
    }
  }
  if (!(s.time >= 0.0) || !std::isfinite(s.time) || !(s.last_dt >= 0.0) ||
      !std::isfinite(s.last_dt) || !std::isfinite(s.dissipated_energy) ||
      !std::isfinite(s.heating_rate)) {
    fail("non-finite or negative time, dt or energy");
  }
  if (s.steps < 0 || s.force_evaluations < 0 || s.last_force_violations < 0 ||
      s.steps_with_violations < 0) {
    fail("negative counter");
  }
}

}  // namespace

struct Simulation::Impl {
  SimulationParams params;
  SimulationState state;  ///< everything carried from step to step (the particles first)
  /// The run's thread count, threads_for(params, state.particles.size()).
  int max_threads;
  int threads;  ///< every parallel loop's thread count: max_threads or fewer (set_active_threads)
  ForceModel model;
  ForceEvaluator evaluator;
  NeighborGrid grid;
  ParticleShifter shifter;

  // State at the start of a multi-stage step.
  std::vector<double> x0, y0, vx0, vy0, density0, ax0, ay0, density_rate0;
  std::vector<double> sum_scratch;  ///< volume_weighted_summation()'s S_i
  /// volume_weighted_summation()'s two sums.
  struct VolumeSums {
    double summation = 0.0, volume = 0.0;
  };
  /// Set by shift() with continuity density, taken by the evaluation that follows it.
  std::optional<VolumeSums> shift_before;

  std::string divergence;
  std::size_t fluid = 0;       ///< particles [0, fluid) are fluid, the rest walls
  Particles::Scratch scratch;  ///< buffers for sorting the arrays by cell

  /// The model and grid for `p`, with `initial` as it is: nothing evaluated.
  struct Bare {};
  Impl(const SimulationParams& p, SimulationState initial, Bare)
      : params(p),
        state(std::move(initial)),
        max_threads(threads_for(p, state.particles.size())),
        threads(max_threads),
        model(force_model(p, threads)),
        evaluator(model),
        grid(p.domain, CubicSpline(p.smoothing_length).support_radius()),
        shifter(p.shifting, p.smoothing_length, p.fluid.rest_density, threads) {
    setup_walls();
  }

  /// Restored: the state's counters and arrays, the derived fields (density, pressure,
  /// accelerations) taken as saved rather than re-evaluated, so nothing is recomputed in
  /// a different order.
  Impl(const SimulationParams& p, SimulationState s) : Impl(p, std::move(s), Bare{}) {}

  Impl(const SimulationParams& p, Particles initial)
      : Impl(p, SimulationState{.particles = std::move(initial)}, Bare{}) {
    wrap_positions();
    if (params.fluid.density == DensityMethod::continuity) {
      // The continuity equation needs an initial density (FluidParams::initial_density).
      switch (params.fluid.initial_density) {
        case InitialDensity::summation: {
          // The summation value, so that both methods start from the same state.
          ForceModel summation = model;
          summation.density_method = DensityMethod::summation;
          build_grid_and_sort();
          ForceEvaluator first(summation);
          first.copy_walls_from(evaluator);
          first.evaluate(state.particles, grid);
          break;
        }
        case InitialDensity::rest:
          std::fill_n(state.particles.density.begin(), fluid, params.fluid.rest_density);
          break;
        case InitialDensity::hydrostatic:
          hydrostatic_density();
          break;
        case InitialDensity::given:
          for (std::size_t i = 0; i < fluid; ++i) {
            const double rho = state.particles.density[i];
            if (!(std::isfinite(rho) && rho > 0.0)) {
              throw std::invalid_argument(
                  "fluid.initial_density: a given initial density must be finite and > 0 at "
                  "every fluid particle");
            }
          }
          break;
      }
    }
    evaluate();
  }

  /// Fluid particles first, then the fixed walls (a stable partition: the identity for a
  /// state this class exported). The walls are put at rest and handed to the evaluator.
  void setup_walls() {
    const std::size_t n = state.particles.size();
    std::vector<std::uint32_t> by_kind;
    by_kind.reserve(n);
    for (const ParticleKind wanted : {ParticleKind::fluid, ParticleKind::wall}) {
      for (std::size_t i = 0; i < n; ++i) {
        if (state.particles.kind[i] == wanted) by_kind.push_back(static_cast<std::uint32_t>(i));
      }
    }
    fluid = static_cast<std::size_t>(
        std::count(state.particles.kind.begin(), state.particles.kind.end(), ParticleKind::fluid));
    bool identity = true;
    for (std::size_t k = 0; k < n && identity; ++k)
      identity = by_kind[k] == k;
    if (!identity) state.particles.permute(by_kind);
    const double w = params.domain.width, hgt = params.domain.height;
    for (std::size_t i = fluid; i < n; ++i) {
      // Wall particles never move (METHOD.md "Momentum": they only exert F_ij); a generalised
      // wall carries its prescribed (tangential) velocity all the same.
      const std::array<double, 2> v =
          params.walls.generalised() ? wall_velocity(params.domain, params.walls,
                                                     state.particles.x[i], state.particles.y[i])
                                     : std::array<double, 2>{0.0, 0.0};
      state.particles.vx[i] = v[0];
      state.particles.vy[i] = v[1];
      state.particles.ax[i] = state.particles.ay[i] = 0.0;
      state.particles.density_rate[i] = 0.0;
      if (params.domain.periodic_x) state.particles.x[i] = wrap_periodic(state.particles.x[i], w);
      if (params.domain.periodic_y) state.particles.y[i] = wrap_periodic(state.particles.y[i], hgt);
    }
    evaluator.set_walls(state.particles.x.data() + fluid, state.particles.y.data() + fluid,
                        state.particles.mass.data() + fluid, n - fluid);
  }

  /// InitialDensity::hydrostatic: p(rho_i) - p(rho0) = rho0 |g| d_i, d_i the depth below
  /// the highest fluid particle along g (with generalised walls, below the free surface half
  /// a lattice spacing above it) (dp/dd = rho0 |g|, the weakly compressible
  /// hydrostatic balance; exact to O(|g| H / c^2)). The inverse of (S-15) is
  /// rho = rho0 + gamma dp / c^2, of (S-16) rho = rho0 (1 + dp / p0)^(1/gamma).
  void hydrostatic_density() {
    // Only along closed axes: along a periodic one g drives a flow, with no column to weigh.
    const FluidParams f = with_closed_axis_gravity(params.fluid, params.domain);
    const double g = std::hypot(f.gravity_x, f.gravity_y);
    if (g == 0.0) {
      std::fill_n(state.particles.density.begin(), fluid, f.rest_density);
      return;
    }
    // Height against gravity: s = -g_hat . r.
    auto height = [&](std::size_t i) {
      return -(f.gravity_x * state.particles.x[i] + f.gravity_y * state.particles.y[i]) / g;
    };
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < fluid; ++i)
      top = std::max(top, height(i));
    if (params.walls.generalised() && fluid > 0) {
      // With generalised walls the lattice's sites stand for cells of side dx around them
      // (the wall's face is dx/2 from the outermost row), so the free surface is dx/2 above
      // the highest particle, dx = sqrt(m / rho0) the lattice spacing (to the lattice sum's
      // rounding, far below 1 %).
      top += 0.5 * lattice_spacing();
    }
    const double c2 = f.sound_speed * f.sound_speed;
    const double p0 = f.rest_density * c2 / f.gamma;  // (S-16) p0 = rho0 c0^2 / gamma
    for (std::size_t i = 0; i < fluid; ++i) {
      const double rise = f.rest_density * g * (top - height(i));
      state.particles.density[i] = f.eos == EquationOfState::isothermal
                                       ? f.rest_density + f.gamma * rise / c2
                                       : f.rest_density * std::pow(1.0 + rise / p0, 1.0 / f.gamma);
    }
  }

  /// dx of the fluid's lattice, sqrt(m / rho0) of the first fluid particle (to the lattice
  /// sum's rounding, far below 1 %); 0 without fluid.
  double lattice_spacing() const {
    return fluid > 0 ? std::sqrt(state.particles.mass[0] / params.fluid.rest_density) : 0.0;
  }

  bool continuity() const { return params.fluid.density == DensityMethod::continuity; }

  /// Wraps the fluid along periodic axes (along a closed axis the walls keep it in, and
  /// check_divergence() ends a run whose fluid got out).
  void wrap_positions() {
    const double w = params.domain.width, hgt = params.domain.height;
    const bool wrap_x = params.domain.periodic_x, wrap_y = params.domain.periodic_y;
    double* x = state.particles.x.data();
    double* y = state.particles.y.data();
    for_each_index(fluid, threads, [&](std::size_t i) {
      if (wrap_x) x[i] = wrap_periodic(x[i], w);
      if (wrap_y) y[i] = wrap_periodic(y[i], hgt);
    });
  }

  /// Builds the grid on the fluid's positions and sorts the fluid's arrays (and the
  /// integrator's copies of the step's start) into its cell order, as the force sweeps
  /// need; the walls stay where they are, after the fluid. Sorting at every evaluation
  /// keeps neighbours close in memory and costs less than a copy: the order changes
  /// little from one evaluation to the next.
  /// `everything`: every array (the shift reads the last evaluation's densities and
  /// accelerations); else only what the evaluation that follows does not recompute
  /// (Particles::permute_state_prefix).
  void build_grid_and_sort(bool everything = false) {
    grid.build(state.particles.x.data(), state.particles.y.data(), fluid, threads);
    const auto& order = grid.sorted();
    if (everything) {
      state.particles.permute_prefix(order, scratch, threads);
    } else {
      state.particles.permute_state_prefix(order, scratch, threads, continuity());
    }
    for (auto* v : {&x0, &y0, &vx0, &vy0, &density0, &ax0, &ay0, &density_rate0}) {
      permute_prefix(*v, order, scratch.real, threads);
    }
  }

  /// One force evaluation at the current positions, velocities (and densities).
  void evaluate() {
    wrap_positions();
    build_grid_and_sort();
    if (shift_before) {
      if (evaluator.needs_density_gradient()) {
        // The sums after the shift come with the evaluation's gradient sweep
        // (ForceEvaluator::prepare_density_gradient: the same bits as the density sweep's).
        start_summation();
        evaluator.prepare_density_gradient(state.particles, grid, sum_scratch.data());
        apply_shift_density(volume_sums());
      } else {
        apply_shift_density(volume_weighted_summation());
      }
    }
    // Summation density is recomputed at every evaluation; continuity density only
    // updates the pressure.
    state.heating_rate = evaluator.evaluate(state.particles, grid);
    ++state.force_evaluations;
  }

  /// Particle shifting (ShiftingParams) at a step's new positions, before the evaluation
  /// there: the grid is built and the arrays sorted first, as the shifter reads them in
  /// cell order. With `half_step_too`, leapfrog's v(n+1/2) in (vx0, vy0) is corrected as
  /// well (sorted along, being one of the integrator's copies). Its pointers are taken
  /// only after the sort, which swaps every array's buffer with the scratch.
  ///
  /// With continuity density the shift moves positions only, and the particles keep their
  /// densities, except for one uniform change: reordering the particles lowers their mean
  /// summation density (S-11), at second order in the disorder the shift removes, which
  /// the integrated density would not see (its mean would rise with every shift: +0.24 %
  /// per 0.5 time units on the default vortex, so the pressure's mean by c^2 times that).
  /// So the shift's change of the volume-weighted mean summation density,
  ///   c = [sum_i V_i S_i(after) - sum_i V_i S_i(before)] / sum_i V_i,   V_i = m_i / rho_i,
  /// is added to every particle's density; the particle-scale part of S_i's change, the
  /// noise the integrated density is free of, is not (docs/NUMERICS.md "Particle shifting").
  /// The sums before the shift are taken here, those after it by the evaluation that
  /// follows every shift, on the grid it builds at the shifted positions anyway
  /// (apply_shift_density).
  void shift(double dt, bool half_step_too = false) {
    if (!params.shifting.active()) return;
    wrap_positions();
    build_grid_and_sort(/*everything=*/true);
    // The sums before the shift come with the shift (ParticleShifter::Summation: the same
    // bits as volume_weighted_summation()'s sweep).
    const bool sums = continuity();
    if (sums) start_summation();
    const ParticleShifter::Summation summation{model.kernel.kind(), sum_scratch.data()};
    const std::optional<WallNeighbours> walls = evaluator.wall_neighbours(state.particles, grid);
    shifter.apply(state.particles, fluid, grid, dt, half_step_too ? vx0.data() : nullptr,
                  half_step_too ? vy0.data() : nullptr, sums ? &summation : nullptr,
                  walls ? &*walls : nullptr);
    if (sums) shift_before = volume_sums();
  }

  /// shift()'s mean density change, from `after`, the sums at the shifted positions on
  /// evaluate()'s new grid (on the shift's own grid a pair its stencil does not reach, in
  /// cells a cell width >= 2h apart, may have come within 2h - 2 max_shift h), taken by
  /// volume_weighted_summation() or, with Antuono's diffusion, by the evaluation's gradient
  /// sweep (the same bits; the gradient then sees the densities before this change).
  void apply_shift_density(const VolumeSums& after) {
    const double change = (after.summation - shift_before->summation) / shift_before->volume;
    shift_before.reset();
    // density0 as well where the integrator keeps one: leapfrog's rho(n+1/2), from which the
    // kick after the evaluation starts (predictor-corrector's rho(n) there is not read again).
    const bool copy = density0.size() >= fluid;
    double* rho = state.particles.density.data();
    double* rho_copy = density0.data();
    for_each_index(fluid, threads, [&](std::size_t i) {
      rho[i] += change;
      if (copy) rho_copy[i] += change;
    });
  }

  /// sum_i V_i S_i and sum_i V_i over the fluid, S_i = sum_j m_j W_ij (S-11, self term
  /// included) on the current grid, V_i = m_i / rho_i of the current densities: serial sums
  /// in cell order (the same for any thread count).
  VolumeSums volume_weighted_summation() {
    start_summation();
    const Particles& p = state.particles;
    sweeps::density_pairs({.grid = &grid,
                           .threads = threads,
                           .smoothing_length = model.kernel.smoothing_length(),
                           .x = p.x.data(),
                           .y = p.y.data(),
                           .mass = p.mass.data(),
                           .sum = sum_scratch.data(),
                           .uniform = false,
                           .kernel = model.kernel.kind()});
    return volume_sums();
  }
  /// volume_weighted_summation()'s first and last parts: sum_scratch set to the self terms
  /// m_i (the pairs' m_j f(q_ij) are added to it next), and the volume-weighted sums of it.
  void start_summation() {
    const Particles& p = state.particles;
    sum_scratch.assign(p.mass.begin(), p.mass.begin() + static_cast<std::ptrdiff_t>(fluid));
  }
  VolumeSums volume_sums() const {
    const Particles& p = state.particles;
    const double h = model.kernel.smoothing_length();
    const double norm = model.kernel.sigma() / (h * h);
    VolumeSums sums;
    for (std::size_t i = 0; i < fluid; ++i) {
      const double volume = p.mass[i] / p.density[i];
      sums.summation += volume * (norm * sum_scratch[i]);
      sums.volume += volume;
    }
    return sums;
  }

  double courant_dt() const {
    // (S-25), the laminar viscosity's and the repulsive walls' bounds (time_step_bound).
    const bool repulsive = fluid != state.particles.size() && !params.walls.generalised();
    return time_step_bound(params, repulsive).dt;
  }

  double max_acceleration() const {
    double max_a2 = 0.0;
    const auto n = static_cast<std::int64_t>(state.particles.size());
    const double* ax = state.particles.ax.data();
    const double* ay = state.particles.ay.data();
    ChunkQueue queue(n, kIndexChunk, threads);
#pragma omp parallel reduction(max : max_a2) num_threads(threads)
    queue.run([&](std::int64_t i) { max_a2 = std::max(max_a2, ax[i] * ax[i] + ay[i] * ay[i]); });
    return std::sqrt(max_a2);
  }

  double choose_dt() const {
    double dt = courant_dt();
    if (params.time.adaptive) {
      // (S-25) force criterion: dt <= 0.25 min_i sqrt(h / |a_i|).
      const double a = max_acceleration();
      if (a > 0.0) {
        dt = std::min(dt, params.time.force_factor * std::sqrt(params.smoothing_length / a));
      }
    }
    const double remaining = params.time.t_end - state.time;
    if (remaining > 0.0 && dt > remaining) dt = remaining;
    return dt;
  }

  /// Particles whose acceleration (at the start of the step) breaks dt <= k sqrt(h/|a|),
  /// i.e. |a| > h (k/dt)^2.
  std::int64_t count_violations(double dt) const {
    const double bound = params.time.force_factor / dt;
    // The relative margin keeps the particle that set an adaptive dt from counting itself.
    const double limit2 = std::pow(params.smoothing_length * bound * bound, 2) * (1.0 + 1e-9);
    const auto n = static_cast<std::int64_t>(state.particles.size());
    const double* ax = state.particles.ax.data();
    const double* ay = state.particles.ay.data();
    std::int64_t count = 0;
    ChunkQueue queue(n, kIndexChunk, threads);
#pragma omp parallel reduction(+ : count) num_threads(threads)
    queue.run([&](std::int64_t i) { count += (ax[i] * ax[i] + ay[i] * ay[i] > limit2) ? 1 : 0; });
    return count;
  }

  void save_start() {
    x0 = state.particles.x;
    y0 = state.particles.y;
    vx0 = state.particles.vx;
    vy0 = state.particles.vy;
    ax0 = state.particles.ax;
    ay0 = state.particles.ay;
    if (continuity()) {
      density0 = state.particles.density;
      density_rate0 = state.particles.density_rate;
    }
  }

  /// (S-23a,b) explicit Euler: v+ = v + a dt, r+ = r + v dt (first order).
  void step_euler(double dt) {
    auto& p = state.particles;
    const double heat_start = state.heating_rate;
    const bool rate = continuity();
    for_each_index(fluid, threads, [&](std::size_t i) {
      p.x[i] += p.vx[i] * dt;
      p.y[i] += p.vy[i] * dt;
      p.vx[i] += p.ax[i] * dt;
      p.vy[i] += p.ay[i] * dt;
      if (rate) p.density[i] += p.density_rate[i] * dt;
    });
    state.dissipated_energy += heat_start * dt;
    shift(dt);
    evaluate();
  }

  /// (S-23c,d) modified Euler: v+ = v + a dt, r+ = r + (v + v+)/2 dt.
  void step_modified_euler(double dt) {
    auto& p = state.particles;
    const double heat_start = state.heating_rate;
    const bool rate = continuity();
    for_each_index(fluid, threads, [&](std::size_t i) {
      const double vx_new = p.vx[i] + p.ax[i] * dt;
      const double vy_new = p.vy[i] + p.ay[i] * dt;
      p.x[i] += 0.5 * (p.vx[i] + vx_new) * dt;
      p.y[i] += 0.5 * (p.vy[i] + vy_new) * dt;
      p.vx[i] = vx_new;
      p.vy[i] = vy_new;
      if (rate) p.density[i] += p.density_rate[i] * dt;
    });
    state.dissipated_energy += heat_start * dt;
    shift(dt);
    evaluate();
  }

  /// (S-24a-f) predictor-corrector. Predict by Euler, evaluate a at the averaged
  /// (midpoint) r and v, then v(n+1) = v + a(n+1/2) dt. The original leaves r(n+1) open;
  /// we take r(n+1) = r + (v(n) + v(n+1))/2 dt, the corrected midpoint velocity, which
  /// keeps the scheme second order. Two force evaluations per step.
  void step_predictor_corrector(double dt) {
    auto& p = state.particles;
    save_start();
    const bool rate = continuity();
    for_each_index(fluid, threads, [&](std::size_t i) {
      // Midpoint of (r, v) and the Euler prediction (r + v dt, v + a dt).
      p.x[i] = x0[i] + 0.5 * vx0[i] * dt;
      p.y[i] = y0[i] + 0.5 * vy0[i] * dt;
      p.vx[i] = vx0[i] + 0.5 * ax0[i] * dt;
      p.vy[i] = vy0[i] + 0.5 * ay0[i] * dt;
      if (rate) p.density[i] = density0[i] + 0.5 * density_rate0[i] * dt;
    });
    evaluate();  // a(n+1/2)
    const double heat_mid = state.heating_rate;
    for_each_index(fluid, threads, [&](std::size_t i) {
      const double vx_new = vx0[i] + p.ax[i] * dt;
      const double vy_new = vy0[i] + p.ay[i] * dt;
      p.x[i] = x0[i] + 0.5 * (vx0[i] + vx_new) * dt;
      p.y[i] = y0[i] + 0.5 * (vy0[i] + vy_new) * dt;
      p.vx[i] = vx_new;
      p.vy[i] = vy_new;
      if (rate) p.density[i] = density0[i] + p.density_rate[i] * dt;
    });
    state.dissipated_energy += heat_mid * dt;
    shift(dt);
    evaluate();  // a(n+1), the next step's start
  }

  /// Kick-drift-kick leapfrog (velocity Verlet): symplectic, one evaluation per step.
  /// The evaluation at r(n+1) uses the predicted velocity v(n+1/2) + a(n) dt/2 (and, for
  /// continuity density, the predicted rho(n+1)) for the velocity-dependent terms.
  void step_leapfrog(double dt) {
    auto& p = state.particles;
    const double half = 0.5 * dt;
    const double heat_start = state.heating_rate;
    const std::size_t n = fluid;  // wall particles never move
    if (!evaluator.reads_velocity()) {
      // Forces of the positions alone: v(n+1/2) can stay in v during the evaluation
      // (the same arithmetic as below, without the copy).
      for_each_index(n, threads, [&](std::size_t i) {
        p.vx[i] += p.ax[i] * half;  // kick
        p.vy[i] += p.ay[i] * half;
        p.x[i] += p.vx[i] * dt;  // drift
        p.y[i] += p.vy[i] * dt;
      });
      shift(dt);
      evaluate();
      for_each_index(n, threads, [&](std::size_t i) {
        p.vx[i] += p.ax[i] * half;  // kick
        p.vy[i] += p.ay[i] * half;
      });
      state.dissipated_energy += 0.5 * (heat_start + state.heating_rate) * dt;
      return;
    }
    vx0.resize(n);  // v(n+1/2)
    vy0.resize(n);
    const bool rate = continuity();
    if (rate) density0.resize(n);  // rho(n+1/2)
    // With shifting, the shift reads v(n+1/2) (as on the path above) and corrects it in
    // both copies; the prediction is made from the corrected copy afterwards.
    const bool shifting = params.shifting.active();
    for_each_index(n, threads, [&](std::size_t i) {
      vx0[i] = p.vx[i] + p.ax[i] * half;  // kick
      vy0[i] = p.vy[i] + p.ay[i] * half;
      p.x[i] += vx0[i] * dt;  // drift
      p.y[i] += vy0[i] * dt;
      p.vx[i] = shifting ? vx0[i] : vx0[i] + p.ax[i] * half;  // prediction for the evaluation only
      p.vy[i] = shifting ? vy0[i] : vy0[i] + p.ay[i] * half;
      if (rate) {
        density0[i] = p.density[i] + p.density_rate[i] * half;
        p.density[i] = density0[i] + p.density_rate[i] * half;
      }
    });
    if (shifting) {
      shift(dt, /*half_step_too=*/true);
      for_each_index(n, threads, [&](std::size_t i) {
        p.vx[i] = vx0[i] + p.ax[i] * half;  // the prediction, from the corrected v(n+1/2)
        p.vy[i] = vy0[i] + p.ay[i] * half;
      });
    }
    evaluate();
    for_each_index(n, threads, [&](std::size_t i) {
      p.vx[i] = vx0[i] + p.ax[i] * half;  // kick
      p.vy[i] = vy0[i] + p.ay[i] * half;
      if (rate) {
        p.density[i] = density0[i] + p.density_rate[i] * half;
        p.pressure[i] = model.eos.pressure(p.density[i]);
      }
    });
    // Trapezoidal heating, consistent with the two half kicks.
    state.dissipated_energy += 0.5 * (heat_start + state.heating_rate) * dt;
  }

  /// Non-finite values, or a density outside its band, end the run.
  bool check_divergence() {
    const double rho0 = params.fluid.rest_density;
    const double low = rho0 * (1.0 - params.divergence.max_density_deviation);
    const double high = rho0 * (1.0 + params.divergence.max_density_deviation);
    const auto& p = state.particles;
    const double w = params.domain.width, hgt = params.domain.height;
    const bool closed_x = !params.domain.periodic_x, closed_y = !params.domain.periodic_y;
    // x * 0 is 0 for a finite x and NaN for an infinite or NaN one: branch-free, so the
    // count below vectorises.
    const double *px = p.x.data(), *py = p.y.data(), *pvx = p.vx.data(), *pvy = p.vy.data();
    const double *prho = p.density.data(), *pax = p.ax.data(), *pay = p.ay.data();
    auto finite = [=](std::size_t i) {
      return px[i] * 0.0 + py[i] * 0.0 + pvx[i] * 0.0 + pvy[i] * 0.0 + prho[i] * 0.0 +
                 pax[i] * 0.0 + pay[i] * 0.0 ==
             0.0;
    };
    // Along a closed axis the walls must keep the fluid in: inside the box, or, with
    // generalised walls, short of their first layer of particles, dx/2 beyond the box's edge
    // (a fluid particle may come closer to the wall particles than its initial dx/2).
    const double margin = params.walls.generalised() ? 0.5 * lattice_spacing() : 0.0;
    auto outside = [=](std::size_t i) {
      return (closed_x & !((px[i] >= -margin) & (px[i] <= w + margin))) |
             (closed_y & !((py[i] >= -margin) & (py[i] <= hgt + margin)));
    };
    auto good = [=](std::size_t i) {
      return finite(i) & (prho[i] >= low) & (prho[i] <= high) & !outside(i);
    };
    // A count of the failing particles first; only when it is not zero the search for the
    // first of them in memory order, so the message is the same for any number of threads.
    const auto n = static_cast<std::int64_t>(fluid);
    std::int64_t failing = 0;
    ChunkQueue queue(n, kIndexChunk, threads);
#pragma omp parallel reduction(+ : failing) num_threads(threads)
    queue.run_chunks([&](std::int64_t begin, std::int64_t end) {
#pragma omp simd reduction(+ : failing)
      for (std::int64_t k = begin; k < end; ++k)
        failing += good(static_cast<std::size_t>(k)) ? 0 : 1;
    });
    std::int64_t first = n;
    for (std::int64_t k = 0; failing > 0 && k < n; ++k) {
      if (!good(static_cast<std::size_t>(k))) {
        first = k;
        break;
      }
    }
    if (first < n) {
      const auto i = static_cast<std::size_t>(first);
      std::ostringstream why;
      why.precision(6);
      why << "step " << state.steps << ", t = " << state.time << ": ";
      if (!finite(i)) {
        why << "non-finite state at particle " << p.id[i];
      } else if (outside(i)) {
        why << "fluid particle " << p.id[i] << " at (" << p.x[i] << ", " << p.y[i]
            << ") left the box through a wall ("
            << (params.walls.generalised() ? "time.cfl too high?)"
                                           : "walls.strength too low, or time.cfl too high?)");
      } else {
        why << "density " << p.density[i] << " at particle " << p.id[i] << " left the band [" << low
            << ", " << high << "] (time.max_density_deviation)";
      }
      divergence = why.str();
      return true;
    }
    return false;
  }
};

Simulation::Simulation(const SimulationParams& params, Particles particles) {
  check_params(params, particles);
  impl_ = std::make_unique<Impl>(params, std::move(particles));
}

Simulation::Simulation(const SimulationParams& params, SimulationState state) {
  check_params(params, state.particles);
  check_state(state);
  impl_ = std::make_unique<Impl>(params, std::move(state));
}

Simulation::~Simulation() = default;

StepStatus Simulation::step() {
  Impl& s = *impl_;
  if (!s.divergence.empty()) return StepStatus::diverged;
  const double dt = s.choose_dt();
  s.state.last_force_violations = s.count_violations(dt);
  if (s.state.last_force_violations > 0) ++s.state.steps_with_violations;
  switch (s.params.time.integrator) {
    case Integrator::euler:
      s.step_euler(dt);
      break;
    case Integrator::modified_euler:
      s.step_modified_euler(dt);
      break;
    case Integrator::predictor_corrector:
      s.step_predictor_corrector(dt);
      break;
    case Integrator::leapfrog:
      s.step_leapfrog(dt);
      break;
  }
  s.state.time += dt;
  s.state.last_dt = dt;
  ++s.state.steps;
  return s.check_divergence() ? StepStatus::diverged : StepStatus::ok;
}

const Particles& Simulation::particles() const {
  return impl_->state.particles;
}
const SimulationParams& Simulation::params() const {
  return impl_->params;
}
double Simulation::time() const {
  return impl_->state.time;
}
std::int64_t Simulation::step_count() const {
  return impl_->state.steps;
}
double Simulation::last_dt() const {
  return impl_->state.last_dt;
}
double Simulation::next_dt() const {
  return impl_->choose_dt();
}
double Simulation::dissipated_energy() const {
  return impl_->state.dissipated_energy;
}
std::int64_t Simulation::force_evaluations() const {
  return impl_->state.force_evaluations;
}
std::int64_t Simulation::last_force_violations() const {
  return impl_->state.last_force_violations;
}
std::int64_t Simulation::steps_with_violations() const {
  return impl_->state.steps_with_violations;
}
const std::string& Simulation::divergence_reason() const {
  return impl_->divergence;
}

int Simulation::threads() const {
  return impl_->max_threads;
}

void Simulation::set_active_threads(int n) {
  Impl& s = *impl_;
  s.threads = n <= 0 ? s.max_threads : std::min(n, s.max_threads);
  s.model.threads = s.threads;
  s.evaluator.set_threads(s.threads);
  s.shifter.set_threads(s.threads);
}

int Simulation::active_threads() const {
  return impl_->threads;
}

ActiveTerms Simulation::active_terms() const {
  ActiveTerms terms;
  terms.artificial_viscosity = impl_->params.fluid.viscosity.artificial();
  terms.laminar_viscosity = impl_->params.fluid.viscosity.laminar();
  terms.continuity_density = impl_->continuity();
  terms.adaptive_time_step = impl_->params.time.adaptive;
  terms.walls = impl_->fluid < impl_->state.particles.size();
  terms.gravity = impl_->params.fluid.has_gravity();
  terms.particle_shifting = impl_->params.shifting.active();
  return terms;
}

SimulationState Simulation::state() const {
  return impl_->state;
}

Diagnostics Simulation::diagnostics() const {
  Diagnostics d;
  d.step = impl_->state.steps;
  d.time = impl_->state.time;
  d.dt = impl_->state.last_dt;
  d.dissipated_energy = impl_->state.dissipated_energy;
  d.dt_force_violations = impl_->state.last_force_violations;
  d.wall_energy = impl_->evaluator.wall_energy(impl_->state.particles, impl_->fluid);
  // The potential -m g . r only along closed axes (along a periodic one g's work is in the
  // dissipated energy: FluidParams::gravity_x).
  measure(impl_->state.particles,
          with_closed_axis_gravity(impl_->params.fluid, impl_->params.domain), d, impl_->threads);
  return d;
}

}  // namespace sph

// Google Benchmark of the SPH core's parts on the plain Taylor-Green scene
// (taylor_green_plain.toml) at several particle counts: neighbour grid build, density pass,
// force pass, one whole step; and the two pair sweeps alone in each instruction set's copy
// (pair_sweeps.hpp); and the force pair sweep with continuity density for each kernel, with
// and without the density diffusion, and with summation density for each viscous term (the
// new terms' cost per particle-pass); and on the shipped default scene (taylor_green.toml:
// shifting, Wendland C2) the particle shift alone and one whole step; and the parts of an
// evaluation with generalised walls (the cavity).
//   sph_bench --benchmark_out=sph_bench.csv --benchmark_out_format=csv
// Counters: items_per_second (particle-steps, or particle-passes, per second) and particles
// (the lattice's actual count). Peak memory is measured by bench/end_to_end.py, one process
// per case (one process's peak cannot be split by case).
#include <benchmark/benchmark.h>

#include "app/wait_policy.hpp"
#include "bench_scenes.hpp"
#include "sph/forces.hpp"
#include "sph/neighbor_grid.hpp"
#include "sph/pair_sweeps.hpp"
#include "sph/shifting.hpp"

namespace {

struct Fixture {
  sph::scene::Scene scene;
  sph::Particles particles;
  sph::ForceModel model;
  sph::NeighborGrid grid;
  sph::ForceEvaluator evaluator;

  Fixture(long n, int threads)
      : scene(sph::bench::default_scene(n, threads)),
        particles(sph::scene::make_particles(scene)),
        model{scene.sim.domain,
              sph::CubicSpline(scene.sim.smoothing_length),
              sph::EquationOfStateModel(scene.sim.fluid),
              scene.sim.fluid.viscosity,
              scene.sim.fluid.sound_speed,
              scene.sim.fluid.density,
              threads},
        grid(scene.sim.domain, 2.0 * scene.sim.smoothing_length),
        evaluator(model) {
    // The sweeps' precondition: the particles in the grid's cell order.
    grid.build(particles.x.data(), particles.y.data(), particles.size());
    particles.permute(grid.sorted());
    grid.build(particles.x.data(), particles.y.data(), particles.size());
    evaluator.density_sweep(particles, grid);
  }
};

/// items_per_second = particle-steps (particle-passes) per second; ns per particle-step is
/// its inverse (bench/performance_report.py).
void report(benchmark::State& state, std::size_t n) {
  const double items = static_cast<double>(state.iterations()) * static_cast<double>(n);
  state.SetItemsProcessed(static_cast<std::int64_t>(items));
  state.counters["particles"] = static_cast<double>(n);
}

void BM_NeighborBuild(benchmark::State& state) {
  Fixture f(state.range(0), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    f.grid.build(f.particles.x.data(), f.particles.y.data(), f.particles.size(), f.model.threads);
    benchmark::ClobberMemory();
  }
  report(state, f.particles.size());
}

void BM_DensityPass(benchmark::State& state) {
  Fixture f(state.range(0), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    f.evaluator.density_sweep(f.particles, f.grid);
    benchmark::ClobberMemory();
  }
  report(state, f.particles.size());
}

void BM_ForcePass(benchmark::State& state) {
  Fixture f(state.range(0), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.evaluator.force_sweep(f.particles, f.grid));
    benchmark::ClobberMemory();
  }
  report(state, f.particles.size());
}

void BM_Step(benchmark::State& state) {
  sph::scene::Scene scene =
      sph::bench::default_scene(state.range(0), static_cast<int>(state.range(1)));
  sph::Simulation sim(scene.sim, sph::scene::make_particles(scene));
  // The first step sorts the lattice's row order into cell order, a full shuffle the later
  // steps never repeat (the order then changes little): outside the timed loop.
  sim.step();
  for (auto _ : state) {
    sim.step();
    benchmark::ClobberMemory();  // the step alone: no diagnostics (docs/PERFORMANCE.md)
  }
  report(state, sim.particles().size());
}

/// One whole step of the plain Taylor-Green scene with continuity density (S-3) instead of
/// summation, with the density diffusion `form` (delta 0.1) or none: Molteni & Colagrossi's
/// (2009), the periodic scenes' form and the same pair loop as Fourtakas et al.'s, or Antuono
/// et al.'s (2010) with its gradient pass. What the diffusion costs per particle-step, its
/// pair terms and its per-particle passes together.
void BM_ContinuityStep(benchmark::State& state, const char* form) {
  std::vector<std::string> sets = {"fluid.density=continuity"};
  if (std::string(form) != "none") {
    sets.emplace_back(std::string("fluid.density_diffusion=") + form);
    sets.emplace_back("fluid.diffusion_delta=0.1");
  }
  sph::scene::Scene scene = sph::bench::resized_scene("taylor_green_plain.toml", state.range(0),
                                                      static_cast<int>(state.range(1)), sets);
  sph::Simulation sim(scene.sim, sph::scene::make_particles(scene));
  sim.step();  // the first step's full sort outside the timed loop (BM_Step)
  for (auto _ : state) {
    sim.step();
    benchmark::ClobberMemory();  // the step alone: no diagnostics (docs/PERFORMANCE.md)
  }
  report(state, sim.particles().size());
}

/// False (and the benchmark skipped) where this build or CPU lacks the `isa` copy.
bool runs_here(benchmark::State& state, sph::sweeps::Isa isa) {
  if (sph::sweeps::available(isa)) return true;
  state.SkipWithError("instruction set not available here");
  return false;
}

/// The pair sweeps alone (no initialisation or normalisation passes) in the `isa` copy.
void BM_DensityPairs(benchmark::State& state, sph::sweeps::Isa isa) {
  if (!runs_here(state, isa)) return;
  const int threads = static_cast<int>(state.range(1));
  Fixture f(state.range(0), threads);
  std::vector<double> sum(f.particles.size(), 1.0);
  for (auto _ : state) {
    sph::sweeps::density_pairs({.grid = &f.grid,
                                .threads = threads,
                                .smoothing_length = f.model.kernel.smoothing_length(),
                                .x = f.particles.x.data(),
                                .y = f.particles.y.data(),
                                .mass = f.particles.mass.data(),
                                .sum = sum.data(),
                                .uniform = true},
                               isa);
    benchmark::ClobberMemory();
  }
  report(state, f.particles.size());
}

/// (p - pb) / rho^2 of the fixture's particles, as the density sweep leaves it.
std::vector<double> pressure_over_rho2(const Fixture& f) {
  const sph::Particles& p = f.particles;
  std::vector<double> out(p.size());
  const double pb = f.model.eos.background_pressure();
  for (std::size_t i = 0; i < p.size(); ++i)
    out[i] = (p.pressure[i] - pb) / (p.density[i] * p.density[i]);
  return out;
}

/// The force sweep's input for the fixture: the pressure term alone (no viscosity, summation
/// density, uniform mass, the fixture's kernel length); each benchmark turns on its terms.
sph::sweeps::ForcePairs force_input(Fixture& f, int threads,
                                    const std::vector<double>& p_over_rho2) {
  sph::Particles& p = f.particles;
  return {.grid = &f.grid,
          .threads = threads,
          .smoothing_length = f.model.kernel.smoothing_length(),
          .eta2 = 0.0,
          .alpha_c = 0.0,
          .beta = 0.0,
          .x = p.x.data(),
          .y = p.y.data(),
          .vx = p.vx.data(),
          .vy = p.vy.data(),
          .mass = p.mass.data(),
          .density = p.density.data(),
          .p_over_rho2 = p_over_rho2.data(),
          .ax = p.ax.data(),
          .ay = p.ay.data(),
          .density_rate = nullptr,
          .heating = nullptr,
          .viscosity = sph::sweeps::Viscosity::none,
          .continuity = false,
          .uniform = true};
}

void BM_ForcePairs(benchmark::State& state, sph::sweeps::Isa isa) {
  if (!runs_here(state, isa)) return;
  const int threads = static_cast<int>(state.range(1));
  Fixture f(state.range(0), threads);
  const std::vector<double> p_over_rho2 = pressure_over_rho2(f);
  const sph::sweeps::ForcePairs in = force_input(f, threads, p_over_rho2);
  for (auto _ : state) {
    sph::sweeps::force_pairs(in, isa);
    benchmark::ClobberMemory();
  }
  report(state, f.particles.size());
}

/// The density diffusion's forms in the force pair sweep (pair_sweeps.hpp): Fourtakas et al.'s
/// (2019; Molteni & Colagrossi's is the same loop with k = 0) with a hydrostatic part and no
/// gradient arrays, the shipped scenes' form; Antuono et al.'s (2010) with its gradient arrays
/// filled (their own sweep, ForceEvaluator::density_gradient, is not in this figure).
enum class Diffusion { none, fourtakas, antuono };

/// The force pair sweep with continuity density (S-3), the kernel `kernel`, with or without
/// the density diffusion (delta 0.1), in the best instruction set's copy: what a kernel or the
/// diffusion costs per particle-pass.
void BM_ContinuityPairs(benchmark::State& state, sph::KernelKind kernel, Diffusion diffusion) {
  const int threads = static_cast<int>(state.range(1));
  Fixture f(state.range(0), threads);
  const sph::Particles& p = f.particles;
  const std::size_t n = p.size();
  const std::vector<double> p_over_rho2 = pressure_over_rho2(f);
  const double c = 0.1 * f.model.kernel.smoothing_length() * f.model.sound_speed;  // delta h c
  std::vector<double> rate(n), heating(n), gradient(n, 0.01), inverse(n), scaled(n);
  for (std::size_t i = 0; i < n; ++i) {
    inverse[i] = 1.0 / p.density[i];
    scaled[i] = 2.0 * c * p.density[i];
  }
  sph::sweeps::ForcePairs in = force_input(f, threads, p_over_rho2);
  in.density_rate = rate.data();
  in.heating = heating.data();
  in.continuity = true;
  in.kernel = kernel;
  if (diffusion != Diffusion::none) {
    in.diffusion = c;
    in.inverse_density = inverse.data();
    in.diffusion_density = scaled.data();
  }
  if (diffusion == Diffusion::fourtakas) {
    in.hydrostatic_y = -0.01;  // k = rho0 g / c^2 along y (its size does not change the cost)
  }
  if (diffusion == Diffusion::antuono) {
    in.density_gradient_x = in.density_gradient_y = gradient.data();
  }
  for (auto _ : state) {
    sph::sweeps::force_pairs(in);
    benchmark::ClobberMemory();
  }
  report(state, n);
}

/// The force pair sweep with summation density, the Wendland C2 kernel and the viscous
/// terms `viscosity` (alpha 0.5, beta 1; laminar nu 0.01, pair_sweeps.hpp) in the best
/// instruction set's copy: what each viscous term costs per particle-pass.
void BM_ViscousPairs(benchmark::State& state, sph::sweeps::Viscosity viscosity) {
  const int threads = static_cast<int>(state.range(1));
  Fixture f(state.range(0), threads);
  const std::size_t n = f.particles.size();
  const std::vector<double> p_over_rho2 = pressure_over_rho2(f);
  std::vector<double> heating(n);
  sph::sweeps::ForcePairs in = force_input(f, threads, p_over_rho2);
  in.eta2 = 0.01;
  in.alpha_c = 0.5 * f.model.sound_speed;
  in.beta = 1.0;
  in.kinematic_viscosity = 0.01;
  in.heating = heating.data();
  in.viscosity = viscosity;
  in.kernel = sph::KernelKind::wendland_c2;
  for (auto _ : state) {
    sph::sweeps::force_pairs(in, sph::sweeps::best_isa());
    benchmark::ClobberMemory();
  }
  report(state, n);
}

/// The parts of a force evaluation in the lid-driven cavity (lid_driven_cavity.toml:
/// summation density, Wendland C2, laminar viscosity, generalised walls on all four sides)
/// at about state.range(0) fluid particles: `part` 0 the density sweep (the walls' mass
/// joins it), 1 the fluid's force sweep, 2 the walls' terms (extrapolation to the wall
/// particles, then their pressure and viscous terms on the fluid: ForceEvaluator::
/// external_sweep). items_per_second counts fluid particles per pass, so the three rows add
/// up to an evaluation and the third is what the walls cost.
void BM_GeneralisedWalls(benchmark::State& state, int part) {
  const int threads = static_cast<int>(state.range(1));
  const double spacing = 1.0 / std::round(std::sqrt(static_cast<double>(state.range(0))));
  char set[64];
  std::snprintf(set, sizeof set, "particles.spacing=%.17g", spacing);
  sph::scene::Scene scene = sph::scene::load_scene(
      std::string(SPH_SOURCE_DIR) + "/assets/scenes/lid_driven_cavity.toml", {set});
  sph::Particles particles = sph::scene::make_particles(scene);
  std::size_t fluid = 0;  // make_particles lays the fluid first, then the walls
  while (fluid < particles.size() && particles.kind[fluid] == sph::ParticleKind::fluid)
    ++fluid;
  const sph::SimulationParams& p = scene.sim;
  const sph::ForceModel model = sph::force_model(p, threads);
  sph::ForceEvaluator evaluator(model);
  evaluator.set_walls(particles.x.data() + fluid, particles.y.data() + fluid,
                      particles.mass.data() + fluid, particles.size() - fluid);
  particles.resize(fluid);  // the evaluator holds the walls
  sph::NeighborGrid grid(p.domain, 2.0 * p.smoothing_length);
  grid.build(particles.x.data(), particles.y.data(), fluid);
  particles.permute(grid.sorted());
  grid.build(particles.x.data(), particles.y.data(), fluid);
  evaluator.evaluate(particles, grid);
  for (auto _ : state) {
    if (part == 0) evaluator.density_sweep(particles, grid);
    if (part == 1) benchmark::DoNotOptimize(evaluator.force_sweep(particles, grid));
    if (part == 2) benchmark::DoNotOptimize(evaluator.external_sweep(particles, grid));
    benchmark::ClobberMemory();
  }
  report(state, fluid);
}

/// ParticleShifter::apply alone (U, the pair loop, the shifts and the velocity correction)
/// on the default scene's first state, sorted by cell. Each pass starts from the same
/// positions and velocities: copying the four arrays back is inside the timed loop (four
/// streaming copies, beside ~50 neighbours per particle).
void BM_ShiftPass(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  sph::scene::Scene scene = sph::bench::shifted_scene(state.range(0), threads);
  sph::Particles p = sph::scene::make_particles(scene);
  const double h = scene.sim.smoothing_length;
  sph::NeighborGrid grid(scene.sim.domain, 2.0 * h);
  grid.build(p.x.data(), p.y.data(), p.size());
  p.permute(grid.sorted());
  grid.build(p.x.data(), p.y.data(), p.size());
  const sph::Particles start = p;
  sph::ParticleShifter shifter(scene.sim.shifting, h, scene.sim.fluid.rest_density, threads);
  const double dt = scene.sim.time.cfl * h / scene.sim.fluid.sound_speed;  // (S-25)
  for (auto _ : state) {
    p.x = start.x;
    p.y = start.y;
    p.vx = start.vx;
    p.vy = start.vy;
    shifter.apply(p, p.size(), grid, dt);
    benchmark::ClobberMemory();
  }
  report(state, p.size());
}

/// One whole step of the default scene (shift, grid, density, forces, integration).
void BM_ShiftedStep(benchmark::State& state) {
  sph::scene::Scene scene =
      sph::bench::shifted_scene(state.range(0), static_cast<int>(state.range(1)));
  sph::Simulation sim(scene.sim, sph::scene::make_particles(scene));
  sim.step();  // the first step's full shuffle into cell order (BM_Step)
  for (auto _ : state) {
    sim.step();
    benchmark::ClobberMemory();  // the step alone: no diagnostics (docs/PERFORMANCE.md)
  }
  report(state, sim.particles().size());
}

void sizes(benchmark::internal::Benchmark* b) {
  for (const long n : {10000L, 40000L, 160000L, 640000L, 1000000L}) {
    for (const long threads : {1L, 2L})
      b->Args({n, threads});
  }
  b->ArgNames({"particles", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_NeighborBuild)->Apply(sizes);
BENCHMARK(BM_DensityPass)->Apply(sizes);
BENCHMARK(BM_ForcePass)->Apply(sizes);
BENCHMARK(BM_Step)->Apply(sizes);

void pair_sizes(benchmark::internal::Benchmark* b) {
  for (const long threads : {1L, 2L})
    b->Args({160000L, threads});
  b->ArgNames({"particles", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK_CAPTURE(BM_DensityPairs, baseline, sph::sweeps::Isa::baseline)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_DensityPairs, avx2, sph::sweeps::Isa::avx2)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_DensityPairs, avx512, sph::sweeps::Isa::avx512)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ForcePairs, baseline, sph::sweeps::Isa::baseline)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ForcePairs, avx2, sph::sweeps::Isa::avx2)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ForcePairs, avx512, sph::sweeps::Isa::avx512)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityPairs, spline, sph::KernelKind::cubic_spline, Diffusion::none)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityPairs, spline_diffusion, sph::KernelKind::cubic_spline,
                  Diffusion::fourtakas)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityPairs, spline_diffusion_antuono, sph::KernelKind::cubic_spline,
                  Diffusion::antuono)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityPairs, wendland_c2, sph::KernelKind::wendland_c2, Diffusion::none)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityPairs, wendland_c2_diffusion, sph::KernelKind::wendland_c2,
                  Diffusion::fourtakas)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityPairs, wendland_c2_diffusion_antuono, sph::KernelKind::wendland_c2,
                  Diffusion::antuono)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityPairs, wendland_c4, sph::KernelKind::wendland_c4, Diffusion::none)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityStep, plain, "none")->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityStep, diffusion, "molteni")->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ContinuityStep, diffusion_antuono, "antuono")->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ViscousPairs, inviscid, sph::sweeps::Viscosity::none)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ViscousPairs, artificial, sph::sweeps::Viscosity::artificial)
    ->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ViscousPairs, laminar, sph::sweeps::Viscosity::laminar)->Apply(pair_sizes);
BENCHMARK_CAPTURE(BM_ViscousPairs, both, sph::sweeps::Viscosity::both)->Apply(pair_sizes);
void wall_sizes(benchmark::internal::Benchmark* b) {
  for (const long n : {10000L, 40000L}) {
    for (const long threads : {1L, 2L})
      b->Args({n, threads});
  }
  b->ArgNames({"particles", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK_CAPTURE(BM_GeneralisedWalls, density, 0)->Apply(wall_sizes);
BENCHMARK_CAPTURE(BM_GeneralisedWalls, force, 1)->Apply(wall_sizes);
BENCHMARK_CAPTURE(BM_GeneralisedWalls, walls, 2)->Apply(wall_sizes);

void shift_sizes(benchmark::internal::Benchmark* b) {
  for (const long n : {2500L, 40000L, 160000L}) {  // 2500: spacing 0.02, the scene as shipped
    for (const long threads : {1L, 2L})
      b->Args({n, threads});
  }
  b->ArgNames({"particles", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_ShiftPass)->Apply(shift_sizes);
BENCHMARK(BM_ShiftedStep)->Apply(shift_sizes);

}  // namespace

// BENCHMARK_MAIN(), after the waiting policy sph-render runs with (app/wait_policy.hpp).
int main(int argc, char** argv) {
  sph::app::restart_with_short_spin(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

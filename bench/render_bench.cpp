// Renderer throughput: milliseconds per frame of the field and particle renderers against
// the particle count (square lattices of 2.9k to 160k particles, h = 1.3 dx, a density wave
// so the colour map and the PNG filters see a varying field) and the frame size (256^2 to
// 1024^2), and of PNG encoding. llvmpipe runs on the CPU: the figures depend on the core
// count (LP_NUM_THREADS caps it) and are printed with the GL renderer.
//   render_bench --benchmark_out=render_bench.csv --benchmark_out_format=csv
// Columns: ms_per_frame, particles, pixels (the frame's side), fps; BM_DefaultSceneFrame
// also cpu_ms_per_frame (the whole process's CPU time, llvmpipe's threads included: what a
// frame takes from a simulation sharing the cores) against RenderSettings::field_subsampling.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "render/png_io.hpp"
#include "render/renderer.hpp"
#include "render_lattice.hpp"

namespace {

using sph::render::FrameInput;
using sph::render::Image;
using sph::render::Mode;
using sph::render::Renderer;
using sph::render::RenderSettings;

const sph::render::testing::Lattice& lattice(int particles) {
  static std::map<int, sph::render::testing::Lattice> cache;
  auto it = cache.find(particles);
  if (it == cache.end()) {
    const int n = static_cast<int>(std::lround(std::sqrt(particles)));
    auto l = sph::render::testing::square_lattice(n, n);
    for (std::size_t i = 0; i < l.particles.size(); ++i) {
      l.particles.density[i] = 1.0 + 0.01 * std::sin(6.283185307179586 * l.particles.x[i]) *
                                         std::cos(6.283185307179586 * l.particles.y[i]);
    }
    it = cache.emplace(particles, std::move(l)).first;
  }
  return it->second;
}

FrameInput input_of(const sph::render::testing::Lattice& l) {
  FrameInput f;
  f.particles = &l.particles;
  f.width = l.width;
  f.height = l.height;
  f.smoothing_length = l.smoothing_length;
  f.time = 0.25;
  return f;
}

RenderSettings settings(Mode mode, const benchmark::State& state) {
  RenderSettings s;
  s.width = static_cast<int>(state.range(1));
  s.height = s.width;
  s.mode = mode;
  return s;
}

/// Wall seconds since `start`.
double since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The counters of a run of the loop that took `seconds` of wall time in all.
void report(benchmark::State& state, const Renderer& renderer, double seconds) {
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["ms_per_frame"] =
      1e3 * seconds /
      static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["particles"] = static_cast<double>(state.range(0));
  state.counters["pixels"] = static_cast<double>(state.range(1));
  state.SetLabel(renderer.gl_renderer());
}

void BM_RenderField(benchmark::State& state) {
  const auto& l = lattice(static_cast<int>(state.range(0)));
  Renderer renderer(settings(Mode::field, state));
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state)
    benchmark::DoNotOptimize(renderer.render(input_of(l)));
  report(state, renderer, since(start));
}

/// The process's CPU time [s], every thread's.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// A frame like the default scene's: 2916 particles (54 x 54 in the unit box; the scene has
// 50 x 58) at h = 2 dx, 512 x 512, the speed of a Taylor-Green field, by accumulation
// grid: range(0) is RenderSettings::field_subsampling (0: automatic, 4 here).
void BM_DefaultSceneFrame(benchmark::State& state) {
  static const sph::render::testing::Lattice l = [] {
    auto lat = sph::render::testing::square_lattice(54, 54, 1.0, 1.0, 1.0, 2.0);
    for (std::size_t i = 0; i < lat.particles.size(); ++i) {
      const double k = 6.283185307179586;
      lat.particles.vx[i] = std::cos(k * lat.particles.x[i]) * std::sin(k * lat.particles.y[i]);
      lat.particles.vy[i] = -std::sin(k * lat.particles.x[i]) * std::cos(k * lat.particles.y[i]);
    }
    return lat;
  }();
  RenderSettings s;
  s.width = 512;
  s.height = 512;
  s.quantity = sph::render::Quantity::speed;
  s.field_subsampling = static_cast<int>(state.range(0));
  Renderer renderer(s);
  benchmark::DoNotOptimize(renderer.render(input_of(l)));  // range, layout, targets
  const double cpu0 = process_cpu_seconds();
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state)
    benchmark::DoNotOptimize(renderer.render(input_of(l)));
  const double seconds = since(start);
  const double frames =
      static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["ms_per_frame"] = 1e3 * seconds / frames;
  state.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_seconds() - cpu0) / frames;
  state.counters["subsampling"] = static_cast<double>(state.range(0));
  state.SetLabel(renderer.gl_renderer());
}

void BM_RenderParticles(benchmark::State& state) {
  const auto& l = lattice(static_cast<int>(state.range(0)));
  Renderer renderer(settings(Mode::particles, state));
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state)
    benchmark::DoNotOptimize(renderer.render(input_of(l)));
  report(state, renderer, since(start));
}

// What sph-render pays per frame when it encodes on its own thread: render, then write_png.
void BM_RenderFieldAndPng(benchmark::State& state) {
  const auto& l = lattice(static_cast<int>(state.range(0)));
  Renderer renderer(settings(Mode::field, state));
  const auto path = std::filesystem::temp_directory_path() / "sph-render-bench.png";
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state)
    sph::render::write_png(path, renderer.render(input_of(l)));
  const double seconds = since(start);
  std::filesystem::remove(path);
  report(state, renderer, seconds);
}

void BM_PngOnly(benchmark::State& state) {
  const auto& l = lattice(static_cast<int>(state.range(0)));
  Renderer renderer(settings(Mode::field, state));
  const Image image = renderer.render(input_of(l));
  const auto path = std::filesystem::temp_directory_path() / "sph-render-bench-png.png";
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state)
    sph::render::write_png(path, image);
  const double seconds = since(start);
  const auto bytes = std::filesystem::file_size(path);
  std::filesystem::remove(path);
  report(state, renderer, seconds);
  // (A label, not a counter: the CSV reporter needs the same counters in every run.)
  state.SetLabel(std::to_string(bytes / 1024) + " KiB per frame");
}

/// Particle counts (about the default scene's 2.9k up to 160k) by frame sizes.
void sizes(benchmark::internal::Benchmark* b) {
  for (int particles : {2900, 10000, 40000, 160000}) {
    for (int pixels : {256, 512, 1024})
      b->Args({particles, pixels});
  }
}

BENCHMARK(BM_RenderField)->Apply(sizes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DefaultSceneFrame)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderParticles)->Apply(sizes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderFieldAndPng)
    ->Args({2900, 512})
    ->Args({40000, 1024})
    ->Args({160000, 1024})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_PngOnly)
    ->Args({40000, 512})
    ->Args({40000, 1024})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

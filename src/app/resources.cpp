#include "app/resources.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace sph::app {

// Every cost below grows with an input and is counted from the code (doubles are 8 bytes),
// except the libraries' and llvmpipe's, which are measured (bench/memory-estimate.py,
// docs/PERFORMANCE.md "Memory": the estimate against the peak RSS it predicts).

namespace {

// Start-up and the libraries, LLVM (linked by OSMesa) the most of it, loaded even without
// frames: the peak RSS of a 2,900-particle run with --no-render, rounded up.
constexpr std::int64_t kBaseBytes = std::int64_t{56} << 20;

// A fluid particle while the run steps:
//   sph::Particles         10 doubles, id (4), kind (1)                                85
//   Particles::Scratch     the reordering's buffers: one array at a time (8), index, kind 13
//   NeighborGrid           sorted index and cell of each particle                      8
//   ForceEvaluator         (p - pb) / rho^2                                            8
// = 114; and 8 for each value the integrator keeps of a step's start (leapfrog 2, or 3
// with continuity density; predictor-corrector 6 or 8; Euler 0), 8 for the heating
// (viscosity or density diffusion), 16 for the diffusion's 1 / rho and 2 C rho, and for
// Antuono's form 104 more (its gradient 16, density_gradient()'s scratch 88); 32 for particle
// shifting's shifts and velocity corrections.
constexpr std::int64_t kFluidBytes = 114;
constexpr std::int64_t kStepCopyBytes = 8;
constexpr std::int64_t kViscosityBytes = 8;
constexpr std::int64_t kDiffusionBytes = 16;
constexpr std::int64_t kDiffusionGradientBytes = 104;
constexpr std::int64_t kShiftingBytes = 32;
// A wall particle: sph::Particles (85), the force evaluator's x, y, m in its own grid's
// order (24), that grid's index and cell (8).
constexpr std::int64_t kWallBytes = 117;
// Laying the lattice, before the run's arrays exist, per site: x, y, u, v pushed (32), one
// of them reallocated as it grows (8), then all of sph::Particles (85); per wall particle:
// the laid points (16), their copy without duplicates (16), the duplicate check's set
// node (64), the clearance index's copy (16) and its grid (8); per clearance cell 8.
constexpr std::int64_t kSetupSiteBytes = 125;
constexpr std::int64_t kSetupWallBytes = 120;
// A grid cell: its first index and the counting sort's fill position (4 + 4); the force
// evaluator's wall grid has the same cells.
constexpr std::int64_t kCellBytes = 8;

// The renderer. Its GL context, llvmpipe's threads and compiled shaders (measured);
// per pixel: the field's sums (render/field_sums.hpp: planar and interleaved on the CPU and
// the RG32F texture, 8 each where the grid is every pixel's, less on a coarser one), the
// RGBA8 target (4), the read-back (4) and RGB frames (3 each) in flight: the one being
// drawn, FrameWriter's queue of 4 and the one it encodes. Per particle, frames of the
// field: the splats' instance data (16; the sums are added on the CPU, so nothing goes to
// GL); frames of the particles: 240 a particle in all (measured: instance data, its GL
// buffer, llvmpipe's vertex data and binned triangles).
constexpr std::int64_t kRendererBytes = std::int64_t{26} << 20;
constexpr std::int64_t kFramesInFlight = 6;
constexpr std::int64_t kPixelBytes = 3 * 8 + 4 + 4 + 3 * kFramesInFlight;
constexpr std::int64_t kFieldParticleBytes = 16;
// The render thread's snapshots (app/frame_output.hpp): the one being drawn and at most two
// queued, each with x, y, mass, density, vx, vy (6 doubles), the kind (1 byte) and the
// quantity's own array (at most a double).
constexpr std::int64_t kSnapshots = 3;
constexpr std::int64_t kSnapshotParticleBytes = kSnapshots * (6 * 8 + 1 + 8);
constexpr std::int64_t kDiscParticleBytes = 240;

// Files encoded whole in memory, one at a time, per particle (fluid and walls):
//   a VTK file    by_id (8) and the nine arrays in id order (85), the appended block (85),
//                 the document, which copies the block (85) and then grows once more,
//                 copying itself (85)                                                 348
//   a checkpoint  the state's copy (85), the payload (85), the file's bytes (85)       255
// A particle dump streams its text in 64 KiB pieces (its id map, 4, is within these).
constexpr std::int64_t kVtkBytes = 348;
constexpr std::int64_t kCheckpointBytes = 255;

/// The largest count the estimate takes (particles, cells): a hostile scene gives a huge
/// estimate, never an overflow (1e15 x a few kB, summed a few times, stays below 2^63).
constexpr std::int64_t kMaxCount = 1'000'000'000'000'000;

/// A count from floating point, capped at kMaxCount.
std::int64_t capped_count(double value) {
  if (!(value > 0.0)) return 0;
  return static_cast<std::int64_t>(std::min(value, static_cast<double>(kMaxCount)));
}

/// Cells of a grid of cells at least `cell` wide over the box (as NeighborGrid lays them).
std::int64_t cells_over(const sph::Domain& domain, double cell) {
  if (!(cell > 0.0)) return 0;
  const double nx = std::max(1.0, std::floor(domain.width / cell));
  const double ny = std::max(1.0, std::floor(domain.height / cell));
  return capped_count(nx * ny);
}

/// Wall particles as sph::wall_points lays them: round(L / spacing) along each side, one
/// every spacing along a segment, both ends included. A region's outline is known only
/// once the region is evaluated: it is taken as long as the box's perimeter.
std::int64_t wall_count(const sph::scene::Scene& scene) {
  const sph::WallLayout& w = scene.walls;
  const double width = scene.sim.domain.width, height = scene.sim.domain.height;
  if (!(w.spacing > 0.0)) return 0;
  const auto intervals = [&](double length) {
    return std::max(1.0, std::round(length / w.spacing));
  };
  double count = 0.0;
  count += (w.bottom ? intervals(width) : 0.0) + (w.top ? intervals(width) : 0.0);
  count += (w.left ? intervals(height) : 0.0) + (w.right ? intervals(height) : 0.0);
  for (const sph::WallSegment& s : w.segments) {
    count += intervals(std::hypot(s.x1 - s.x0, s.y1 - s.y0)) + 1.0;
  }
  if (!scene.wall_region.empty()) count += 2.0 * (intervals(width) + intervals(height));
  return capped_count(count);
}

/// `count` things of `bytes` each, the count taken in [0, kMaxCount].
std::int64_t times(std::int64_t count, std::int64_t bytes) {
  return std::clamp<std::int64_t>(count, 0, kMaxCount) * bytes;
}

std::optional<std::int64_t> meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::int64_t kib = 0;
  std::string unit;
  while (in >> key >> kib) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kib * 1024;
  }
  return std::nullopt;
}

/// Bytes mapped by this process now (VmSize).
std::int64_t mapped_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmSize:", 0) == 0) {
      std::istringstream fields(line.substr(7));
      std::int64_t kib = 0;
      fields >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

std::optional<std::int64_t> read_number(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  try {
    return std::stoll(text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

constexpr const char* kRemedy = "; increase particles.spacing or shrink domain.size";

std::string gib(std::int64_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f GiB", static_cast<double>(bytes) / (1 << 30));
  return buffer;
}

}  // namespace

std::optional<AvailableMemory> available_memory() {
  std::optional<AvailableMemory> best;
  const auto consider = [&](std::int64_t bytes, const char* source) {
    bytes = std::max<std::int64_t>(bytes, 0);
    if (!best || bytes < best->bytes) best = AvailableMemory{bytes, source};
  };
  if (const auto bytes = meminfo_available()) consider(*bytes, "MemAvailable");
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    consider(static_cast<std::int64_t>(limit.rlim_cur) - mapped_bytes(), "RLIMIT_AS");
  }
  if (const auto max = read_number("/sys/fs/cgroup/memory.max")) {
    const auto current = read_number("/sys/fs/cgroup/memory.current");
    consider(*max - current.value_or(0), "cgroup memory.max");
  }
  return best;
}

std::int64_t peak_resident_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;  // Linux: KiB
}

MemoryInputs memory_inputs(const scene::Scene& scene, const LatticeLayout& layout) {
  const sph::SimulationParams& sim = scene.sim;
  MemoryInputs in;
  in.fluid_particles = capped_count(static_cast<double>(layout.columns) * layout.rows);
  in.wall_particles = wall_count(scene);
  // The grid's cells are support / 2 = h wide (NeighborGrid's default subdivision).
  in.grid_cells = cells_over(sim.domain, scene.lattice.h_over_dx * layout.spacing);
  in.clearance_cells = in.wall_particles > 0 ? cells_over(sim.domain, sim.walls.cutoff) : 0;
  in.frame_width = scene.output.width;
  in.frame_height = scene.output.height;
  in.particle_frames = scene.output.mode == "particles";
  const bool continuity = sim.fluid.density == sph::DensityMethod::continuity;
  switch (sim.time.integrator) {
    case sph::Integrator::euler:
    case sph::Integrator::modified_euler:
      in.step_copies = 0;
      break;
    case sph::Integrator::predictor_corrector:
      in.step_copies = continuity ? 8 : 6;
      break;
    case sph::Integrator::leapfrog:
      in.step_copies = continuity ? 3 : 2;
      break;
  }
  in.viscosity = sim.fluid.viscosity.active();
  in.diffusion = continuity && sim.fluid.diffusion.active();
  in.diffusion_gradient =
      in.diffusion && sim.fluid.diffusion.form == sph::DensityDiffusion::antuono;
  in.shifting = sim.shifting.active();
  return in;
}

MemoryEstimate estimate_memory(const MemoryInputs& in) {
  const std::int64_t fluid = std::clamp<std::int64_t>(in.fluid_particles, 0, kMaxCount);
  const std::int64_t walls = std::clamp<std::int64_t>(in.wall_particles, 0, kMaxCount);
  const std::int64_t all = fluid + walls;
  MemoryEstimate e;
  e.base = kBaseBytes;
  e.setup = times(fluid, kSetupSiteBytes) + times(walls, kSetupWallBytes) +
            times(in.clearance_cells, kCellBytes);
  const std::int64_t per_fluid =
      kFluidBytes + kStepCopyBytes * std::clamp(in.step_copies, 0, 8) +
      (in.viscosity || in.diffusion ? kViscosityBytes : 0) + (in.diffusion ? kDiffusionBytes : 0) +
      (in.diffusion_gradient ? kDiffusionGradientBytes : 0) + (in.shifting ? kShiftingBytes : 0);
  e.particles = times(fluid, per_fluid) + times(walls, kWallBytes);
  e.grid = times(in.grid_cells, walls > 0 ? 2 * kCellBytes : kCellBytes);
  if (in.render) {
    const std::int64_t pixels =
        std::int64_t{std::max(in.frame_width, 0)} * std::max(in.frame_height, 0);
    e.frames = kRendererBytes + times(pixels, kPixelBytes);
    e.frames += times(all, kSnapshotParticleBytes);
    e.frames += times(all, in.particle_frames ? kDiscParticleBytes : kFieldParticleBytes);
  }
  e.output = std::max(in.vtk ? times(all, kVtkBytes) : 0,
                      in.checkpoint ? times(all, kCheckpointBytes) : 0);
  return e;
}

std::int64_t estimate_peak_bytes(const MemoryInputs& inputs) {
  return estimate_memory(inputs).peak();
}

void count_particles(MemoryInputs& inputs, const sph::Particles& particles) {
  const auto walls = std::count(particles.kind.begin(), particles.kind.end(), ParticleKind::wall);
  inputs.wall_particles = static_cast<std::int64_t>(walls);
  inputs.fluid_particles = static_cast<std::int64_t>(particles.size()) - inputs.wall_particles;
}

std::string setup_memory_refusal(const MemoryInputs& inputs,
                                 const std::optional<AvailableMemory>& available) {
  const MemoryEstimate e = estimate_memory(inputs);
  const std::int64_t need = e.base + e.setup;
  if (!available || need <= available->bytes) return "";
  const std::string clearance =
      inputs.clearance_cells > 0
          ? " (with a grid of " + std::to_string(inputs.clearance_cells) + " cells of walls.cutoff)"
          : "";
  return "the scene lays up to " + std::to_string(inputs.fluid_particles) + " particles and " +
         std::to_string(inputs.wall_particles) + " wall particles, which need about " + gib(need) +
         " to lay" + clearance + "; this machine has " + gib(available->bytes) + " available (" +
         available->source + ")" + kRemedy;
}

std::string memory_refusal(const MemoryInputs& inputs,
                           const std::optional<AvailableMemory>& available) {
  const MemoryEstimate e = estimate_memory(inputs);
  const std::int64_t need = e.peak();
  if (!available || need <= available->bytes) return "";
  std::string parts = "particles " + gib(e.particles) + ", grid " + gib(e.grid);
  if (e.frames > 0) parts += ", frames " + gib(e.frames);
  if (e.output > 0) parts += ", VTK or checkpoint encoding " + gib(e.output);
  parts += ", libraries " + gib(e.base);
  return "the scene's " + std::to_string(inputs.fluid_particles) + " particles (and " +
         std::to_string(inputs.wall_particles) + " wall particles) need about " + gib(need) + " (" +
         parts + "); this machine has " + gib(available->bytes) + " available (" +
         available->source + ")" + kRemedy;
}

}  // namespace sph::app

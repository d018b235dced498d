#pragma once
/// \file resources.hpp
/// What a run will need of the machine, checked before it is allocated: a scene asking for
/// more memory than the machine holds is refused with the estimate, not killed later by the
/// kernel's out-of-memory killer or ended by std::bad_alloc.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>

#include "scene/scene.hpp"
#include "sph/lattice.hpp"
#include "sph/particles.hpp"

namespace sph::app {

/// Everything a run's peak memory grows with, known before the run allocates it.
struct MemoryInputs {
  /// Fluid particles; before the lattice is laid, its sites (the most the fill can select).
  std::int64_t fluid_particles = 0;
  /// Wall particles; before they are laid, the count their keys give (a region's outline
  /// taken as long as the box's perimeter).
  std::int64_t wall_particles = 0;
  std::int64_t grid_cells = 0;  ///< cells of the neighbour grid (cells of width h)
  /// Cells of the grid that keeps the fluid clear of the walls while the lattice is laid
  /// (cells of width walls.cutoff; 0 without walls).
  std::int64_t clearance_cells = 0;
  int frame_width = 0;              ///< frame size [pixels]
  int frame_height = 0;             ///< [pixels]
  bool render = false;              ///< frames are rendered
  bool particle_frames = false;     ///< the frames draw the particles (output.mode = "particles")
  bool vtk = false;                 ///< .vtp files are written (--vtk-every)
  bool checkpoint = false;          ///< checkpoints are written (--checkpoint-every)
  int step_copies = 2;              ///< per-particle values the integrator keeps of a step's start
  bool viscosity = false;           ///< artificial viscosity (its heating, per particle)
  bool diffusion = false;           ///< density diffusion (its heating and pair arrays)
  bool diffusion_gradient = false;  ///< Antuono's form (its gradients and their scratch)
  bool shifting = false;            ///< particle shifting (its shifts and velocity corrections)
};

/// The estimate's parts [bytes]; resources.cpp counts each from the code.
struct MemoryEstimate {
  std::int64_t base = 0;       ///< start-up and libraries (LLVM, OSMesa), always resident
  std::int64_t setup = 0;      ///< laying the lattice and the walls, before the run's arrays
  std::int64_t particles = 0;  ///< the run's per-particle arrays, fluid and walls
  std::int64_t grid = 0;       ///< the neighbour grids' cells
  std::int64_t frames = 0;     ///< the renderer: its context, frames in flight, particle buffers
  std::int64_t output = 0;     ///< the largest file encoded whole in memory (VTK, checkpoint)

  /// The peak: setup comes before the run's arrays exist, and the rest coexist.
  std::int64_t peak() const { return base + std::max(setup, particles + grid + frames + output); }
};

/// The inputs of a scene whose lattice is laid out as `layout`, before it is walked (the
/// scene layer's LayoutCheck): sites, walls, grid cells from the scene's keys, and the
/// physics that adds per-particle arrays. render, vtk and checkpoint are the command line's
/// and left false. Counts are computed in floating point and capped, so a hostile spacing
/// gives a huge estimate, not an overflow.
MemoryInputs memory_inputs(const scene::Scene& scene, const LatticeLayout& layout);

/// Replaces the counts of sites and walls by those of the particles laid (make_particles).
void count_particles(MemoryInputs& inputs, const sph::Particles& particles);

/// The estimate, part by part.
MemoryEstimate estimate_memory(const MemoryInputs& inputs);

/// The estimated peak resident memory of the run [bytes]: estimate_memory(inputs).peak().
std::int64_t estimate_peak_bytes(const MemoryInputs& inputs);

/// Memory this process can still use [bytes], and where the figure comes from: the least of
/// /proc/meminfo's MemAvailable, the address-space limit (RLIMIT_AS, less what is mapped)
/// and the cgroup's memory.max (less memory.current). nullopt when none can be read.
struct AvailableMemory {
  std::int64_t bytes = 0;
  std::string source;  ///< "MemAvailable", "RLIMIT_AS" or "cgroup memory.max"
};
std::optional<AvailableMemory> available_memory();

/// The most memory this process has held resident so far (getrusage's ru_maxrss, the peak
/// RSS) [bytes]; 0 where it cannot be read.
std::int64_t peak_resident_bytes();

/// The check before the lattice is laid: "" when laying it (base + setup, from the sites)
/// fits in `available` (or that is unknown), else the one-line refusal with the estimate.
std::string setup_memory_refusal(const MemoryInputs& inputs,
                                 const std::optional<AvailableMemory>& available);

/// The check once the particles are laid (count_particles), before the run allocates its
/// arrays, frames and files: "" when the peak fits in `available` (or that is unknown),
/// else the one-line refusal with the estimate and its parts.
std::string memory_refusal(const MemoryInputs& inputs,
                           const std::optional<AvailableMemory>& available);

}  // namespace sph::app

// sph_memory_estimate SCENE.toml [--set KEY=VALUE ...] [--no-render] [--vtk] [--checkpoint]
// Prints the peak memory sph-render's check estimates for the scene (app/resources.hpp),
// part by part, one "name bytes" line each, with the particles laid as sph-render lays
// them: the estimates bench/memory-estimate.py compares with the peak RSS of real runs.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "app/resources.hpp"
#include "scene/scene.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(
        "usage: sph_memory_estimate SCENE.toml [--set KEY=VALUE ...] [--no-render] [--vtk] "
        "[--checkpoint]\n",
        stderr);
    return 2;
  }
  std::vector<std::string> overrides;
  bool render = true, vtk = false, checkpoint = false;
  for (int k = 2; k < argc; ++k) {
    if (std::strcmp(argv[k], "--set") == 0 && k + 1 < argc) {
      overrides.emplace_back(argv[++k]);
    } else if (std::strcmp(argv[k], "--no-render") == 0) {
      render = false;
    } else if (std::strcmp(argv[k], "--vtk") == 0) {
      vtk = true;
    } else if (std::strcmp(argv[k], "--checkpoint") == 0) {
      checkpoint = true;
    } else {
      std::fprintf(stderr, "sph_memory_estimate: unknown argument '%s'\n", argv[k]);
      return 2;
    }
  }
  sph::app::MemoryInputs inputs;
  try {
    sph::scene::Scene scene = sph::scene::load_scene(
        argv[1], overrides, [&](const sph::scene::Scene& s, const sph::LatticeLayout& layout) {
          inputs = sph::app::memory_inputs(s, layout);
        });
    sph::app::count_particles(inputs, sph::scene::make_particles(scene));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph_memory_estimate: %s\n", e.what());
    return 2;
  }
  inputs.render = render;
  inputs.vtk = vtk;
  inputs.checkpoint = checkpoint;
  const sph::app::MemoryEstimate e = sph::app::estimate_memory(inputs);
  const std::pair<const char*, long long> lines[] = {{"fluid_particles", inputs.fluid_particles},
                                                     {"wall_particles", inputs.wall_particles},
                                                     {"grid_cells", inputs.grid_cells},
                                                     {"base", e.base},
                                                     {"setup", e.setup},
                                                     {"particles", e.particles},
                                                     {"grid", e.grid},
                                                     {"frames", e.frames},
                                                     {"output", e.output},
                                                     {"peak", e.peak()}};
  for (const auto& [name, value] : lines)
    std::printf("%s %lld\n", name, value);
  return 0;
}

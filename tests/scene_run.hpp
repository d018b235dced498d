#pragma once
// Shipped or written scenes loaded and started as the command line does, for the tests that
// drive the core through scene files (walls_test, generalised_walls_test).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::testing {

/// assets/scenes/NAME.toml.
inline std::filesystem::path scene_path(const std::string& name) {
  return std::filesystem::path(SPH_SOURCE_DIR) / "assets" / "scenes" / (name + ".toml");
}

/// Writes `text` to TempDir()/folder/NAME.toml and returns its path.
inline std::filesystem::path write_scene(const std::string& folder, const std::string& name,
                                         const std::string& text) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / folder;
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (name + ".toml");
  std::ofstream(path) << text;
  return path;
}

/// A scene loaded with `overrides`, and its simulation on `threads` threads (every one of
/// them, whatever the particle count).
struct SceneRun {
  scene::Scene scene;
  std::unique_ptr<Simulation> sim;
};
inline SceneRun start(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides = {}, int threads = 1) {
  SceneRun run{scene::load_scene(file, overrides), nullptr};
  run.scene.sim.threads = threads;
  run.scene.sim.min_particles_per_thread = 1;
  Particles particles = scene::make_particles(run.scene);
  run.sim = std::make_unique<Simulation>(run.scene.sim, std::move(particles));
  return run;
}

}  // namespace sph::testing

#pragma once
// The benchmark's scenes: the shipped TOML scenes, resized by particle count. Shared with
// the tests through the same scene files and the same loader.

#include <cmath>
#include <string>

#include "scene/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::bench {

/// The plain Taylor-Green scene (taylor_green_plain.toml, the assignment's method: summation
/// density, isothermal EOS, no viscosity, leapfrog) with the spacing set for about `particles`
/// particles in its unit box.
inline sph::scene::Scene default_scene(long particles, int threads) {
  const double spacing = 1.0 / std::round(std::sqrt(static_cast<double>(particles)));
  char set[64];
  std::snprintf(set, sizeof set, "particles.spacing=%.17g", spacing);
  sph::scene::Scene scene = sph::scene::load_scene(
      std::string(SPH_SOURCE_DIR) + "/assets/scenes/taylor_green_plain.toml", {set});
  scene.sim.threads = threads;
  return scene;
}

}  // namespace sph::bench

#pragma once
// The benchmark's scenes: the shipped TOML scenes, resized by particle count. Shared with
// the tests through the same scene files and the same loader.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::bench {

/// The shipped scene `file` (in assets/scenes) with the spacing set for about `particles`
/// particles in its unit box, and the --set overrides `more` ("key=value").
inline sph::scene::Scene resized_scene(const char* file, long particles, int threads,
                                       std::vector<std::string> more = {}) {
  const double spacing = 1.0 / std::round(std::sqrt(static_cast<double>(particles)));
  char set[64];
  std::snprintf(set, sizeof set, "particles.spacing=%.17g", spacing);
  more.insert(more.begin(), set);
  sph::scene::Scene scene =
      sph::scene::load_scene(std::string(SPH_SOURCE_DIR) + "/assets/scenes/" + file, more);
  scene.sim.threads = threads;
  return scene;
}

/// The plain Taylor-Green scene (taylor_green_plain.toml, the assignment's method: summation
/// density, isothermal EOS, no viscosity, leapfrog) with the spacing set for about `particles`
/// particles in its unit box.
inline sph::scene::Scene default_scene(long particles, int threads) {
  return resized_scene("taylor_green_plain.toml", particles, threads);
}

/// The shipped default scene (taylor_green.toml: the plain scene's vortex by delta+-SPH,
/// particle shifting with the Wendland C2 kernel at h/dx = 2 and continuity density with
/// Antuono et al.'s diffusion), resized likewise.
inline sph::scene::Scene shifted_scene(long particles, int threads) {
  return resized_scene("taylor_green.toml", particles, threads);
}

}  // namespace sph::bench

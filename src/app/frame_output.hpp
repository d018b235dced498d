#pragma once
/// \file frame_output.hpp
/// The run's PNG frames: at output.fps per unit of simulated time, rendered headless and
/// encoded by a writer thread into DIR/frames/frame_NNNNNN.png.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <utility>

#include "io/checkpoint.hpp"
#include "render/frame_schedule.hpp"
#include "render/frame_writer.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::app {

/// The default colour range of density and pressure, fixed for the run (see the .cpp).
std::pair<double, double> physical_range(const sph::scene::Scene& scene, double max_speed);

/// The renderer's settings for `scene`. Throws UsageError naming the scene file and key for
/// an unknown output.mode, output.color or output.colormap: called before the output
/// folder is touched, so such a scene changes nothing.
sph::render::RenderSettings frame_settings(const sph::scene::Scene& scene,
                                           double initial_max_speed);

class FrameOutput {
 public:
  FrameOutput(const sph::scene::Scene& scene, const std::filesystem::path& dir,
              double initial_max_speed);

  /// Renders the frames due at the simulation's time (at most one per call).
  void maybe_render(const sph::Simulation& sim);
  /// The final state always gets a frame, unless one was just taken at this time.
  void final_frame(const sph::Simulation& sim);
  /// Waits until every queued frame is written; throws IoError if one failed. The writer
  /// goes on taking frames afterwards (a checkpoint drains it, so it counts written frames).
  void drain();
  /// Writes what is queued and stops the writer; throws IoError if a frame failed.
  void finish();
  std::int64_t frames() const { return frames_; }

  /// Where the frames had got, for a checkpoint; restore() continues from there.
  void save(sph::io::OutputProgress& progress) const;
  void restore(const sph::io::OutputProgress& progress);

 private:
  void render(const sph::Simulation& sim);

  std::filesystem::path dir_;
  std::unique_ptr<sph::render::Renderer> renderer_;
  std::unique_ptr<sph::render::FrameSchedule> schedule_;
  std::unique_ptr<sph::render::FrameWriter> writer_;
  std::int64_t frames_ = 0;
  double last_time_ = -1.0;
};

}  // namespace sph::app

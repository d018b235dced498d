#pragma once
/// \file frame_output.hpp
/// The run's PNG frames: at output.fps per unit of simulated time, drawn headless by a
/// render thread (which owns the GL context) and encoded by a writer thread into
/// DIR/frames/frame_NNNNNN.png, while the simulation goes on.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "io/checkpoint.hpp"
#include "render/frame_schedule.hpp"
#include "render/frame_writer.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::app {

/// The renderer's settings for `scene`. Throws UsageError naming the scene file and key for
/// an unknown output.mode, output.color or output.colormap: called before the output
/// folder is touched, so such a scene changes nothing.
sph::render::RenderSettings frame_settings(const sph::scene::Scene& scene,
                                           double initial_max_speed);

/// Copies into `to` the arrays of `from` that a frame of `quantity` reads (positions,
/// masses, densities, kinds and velocities, which the automatic colour range reads for every
/// quantity; pressures for pressure, dye for dye, ids for id); the others are left empty.
/// Reuses `to`'s storage.
void copy_frame_arrays(const sph::Particles& from, sph::render::Quantity quantity,
                       sph::Particles& to);

/// Snapshots waiting for the render thread at most: the simulation waits when they are
/// queued. With the one being drawn, at most kFrameQueueDepth + 1 snapshots exist.
inline constexpr std::size_t kFrameQueueDepth = 2;

class FrameOutput {
 public:
  /// Starts the render thread, which creates the renderer (its GL context) and compiles
  /// the shaders; throws what the renderer's constructor throws.
  FrameOutput(const sph::scene::Scene& scene, const std::filesystem::path& dir,
              double initial_max_speed);
  /// Stops the render thread; frames still queued are dropped (finish() writes them).
  ~FrameOutput();
  FrameOutput(const FrameOutput&) = delete;
  FrameOutput& operator=(const FrameOutput&) = delete;

  /// Queues the frame due at the simulation's time (at most one per call): a snapshot of
  /// the arrays the frame needs, drawn by the render thread. Blocks while kFrameQueueDepth
  /// snapshots wait. Throws IoError if an earlier frame failed (drawing or writing).
  void maybe_render(const sph::Simulation& sim);
  /// The final state always gets a frame, unless one was just taken at this time.
  void final_frame(const sph::Simulation& sim);
  /// Waits until every queued frame is drawn and written; throws IoError if one failed.
  /// The threads go on taking frames afterwards (a checkpoint drains them, so it counts
  /// written frames).
  void drain();
  /// Draws and writes what is queued and stops both threads; throws IoError if a frame
  /// failed.
  void finish();
  /// Whether a frame is queued, being drawn or being written: the render and writer threads
  /// then want CPU time (the run lends them a core, run.cpp).
  bool in_flight() const;
  /// Frames queued so far (after drain() or finish(): written).
  std::int64_t frames() const { return frames_; }

  /// Where the frames had got, for a checkpoint (call drain() first); restore() continues
  /// from there.
  void save(sph::io::OutputProgress& progress) const;
  void restore(const sph::io::OutputProgress& progress);

 private:
  /// A frame for the render thread: the arrays it reads and where it goes.
  struct Job {
    sph::Particles particles;
    sph::render::FrameInput input;
    std::filesystem::path path;
  };

  void submit(const sph::Simulation& sim);
  void start(const sph::render::RenderSettings& settings);
  void stop();
  void render_loop(const sph::render::RenderSettings& settings);
  void render_job(sph::render::Renderer& renderer, Job& job);
  void throw_if_failed() const;

  std::filesystem::path dir_;
  sph::render::RenderSettings settings_;
  std::unique_ptr<sph::render::FrameSchedule> schedule_;
  std::int64_t frames_ = 0;
  double last_time_ = -1.0;

  // Shared with the render thread, under mutex_. The thread uses writer_ only while it
  // draws a job (busy_), so drain() may replace it once the thread is idle.
  mutable std::mutex mutex_;
  std::condition_variable work_;  ///< to the render thread: a job, or stop
  std::condition_variable done_;  ///< to the simulation: a job taken or drawn, or ready
  std::deque<Job> queue_;
  std::vector<sph::Particles> spare_;  ///< drawn snapshots, reused
  bool busy_ = false;
  bool stopping_ = false;
  bool ready_ = false;
  std::exception_ptr startup_error_;
  std::string error_;  ///< the first frame that failed, with its message
  std::optional<std::pair<double, double>> range_;
  std::unique_ptr<sph::render::FrameWriter> writer_;
  std::thread thread_;
};

}  // namespace sph::app

#pragma once
/// \file run.hpp
/// One sph-render run: the scene (or the checkpoint resumed), its output folder, the writers
/// (CSV, dumps, VTK, frames), the step loop, its checkpoints and how it ended.

#include <filesystem>
#include <memory>
#include <optional>

#include "app/interrupt.hpp"
#include "app/options.hpp"
#include "io/checkpoint.hpp"
#include "io/diagnostics_csv.hpp"
#include "io/output_dir.hpp"
#include "io/run_summary.hpp"
#include "io/vtk.hpp"
#include "scene/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::app {

class FrameOutput;

/// Exit codes (documented in --help and README.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitDiverged = 3;
inline constexpr int kExitOutput = 4;

class Run {
 public:
  /// Reads the checkpoint (--resume) or the scene, builds the simulation and checks every
  /// setting the run will need (render names, video name, ffmpeg); writes nothing. Throws
  /// UsageError, scene::SceneError or io::InputError (exit 2).
  explicit Run(const Options& options);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// Takes the output folder, steps to the end and returns the exit code. Once run.json is
  /// written, an exception sets its status to "failed" with the message before it leaves.
  int execute();

 private:
  void load_scene();
  void check_outputs() const;
  void open_outputs();
  void fill_summary_header();
  void write_initial_outputs();
  bool step_loop();
  void write_step_outputs(bool last);
  void save_checkpoint(double wall_seconds);
  int finish(bool diverged);
  void fill_summary_totals();
  int run_helpers(int exit_code);
  int encode_video();
  double elapsed() const;
  /// The output folder as an absolute path (what the helper scripts are given).
  std::filesystem::path absolute_out() const;

  Options options_;
  std::optional<sph::io::Checkpoint> checkpoint_;
  sph::scene::Scene scene_;
  std::unique_ptr<sph::Simulation> sim_;
  std::size_t particle_count_ = 0;
  sph::io::RunSettings settings_;
  std::optional<long long> max_steps_;
  bool render_ = false;

  sph::io::OutputLock lock_;
  std::optional<sph::io::DiagnosticsCsv> csv_;
  sph::io::RunSummary summary_;
  std::unique_ptr<FrameOutput> frames_;
  std::optional<sph::io::VtkSeries> vtk_;
  std::optional<InterruptScope> interrupts_;

  sph::Diagnostics initial_;   ///< the step-0 row: drifts are relative to it
  sph::Diagnostics last_row_;  ///< the last row written to the CSV
  double momentum_norm_ = 1.0;
  double previous_wall_ = 0.0;    ///< wall time of the run before it was resumed [s]
  double next_checkpoint_ = 0.0;  ///< simulated time of the next checkpoint
  double start_ = 0.0;            ///< steady clock at the start of the loop [s]
  double wall_ = 0.0;             ///< wall time spent stepping, resumed runs included [s]
  /// An interrupted run's checkpoint is written (by the step loop, or after the final
  /// outputs, the chart or the video when the signal came while those were made).
  bool interrupted_checkpoint_ = false;
};

}  // namespace sph::app

#pragma once
/// \file run_summary.hpp
/// DIR/run.json: what ran, how long, how well it conserved, and how it ended.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "sph/simulation.hpp"

namespace sph::io {

struct RunSummary {
  std::string status = "running";  ///< running | completed | diverged | interrupted
  std::string message;             ///< why it stopped, when not completed
  std::string scene_name;
  std::string scene_file;
  std::string scene_toml;  ///< the scene as resolved, every --set applied
  std::int64_t particles = 0;
  double total_mass = 0.0;  ///< sum of the fluid particles' masses m_i [mass]
  std::int64_t steps = 0;
  double time = 0.0;
  double t_end = 0.0;
  double last_dt = 0.0;
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  std::int64_t peak_resident_bytes = 0;  ///< the process's peak RSS at the end of the run
  int threads = 1;  ///< the most threads a step ran on (--threads, capped to the cores)
  /// Whether the thread count followed the load (sph::app::ThreadGovernor; --fixed-threads
  /// turns it off), the count the last steps ran on, and how often the count changed.
  bool adaptive_threads = false;
  int threads_at_end = 1;
  std::int64_t thread_changes = 0;
  std::string pair_sweeps = "baseline";  ///< the pair sweeps' instruction set (sph::sweeps)
  std::int64_t force_evaluations = 0;
  std::int64_t steps_with_force_violations = 0;
  double relative_energy_drift = 0.0;    ///< (E - E0) / max(|E0|, KE0, KE) (sph::relative_drifts)
  double relative_momentum_drift = 0.0;  ///< |P - P0| / sum m |v| at t = 0
  /// False where walls push or gravity pulls: then the fluid's momentum changes by their
  /// impulse and its drift measures no error (momentum_note says why).
  bool momentum_conserved = true;
  std::string momentum_note;
  double fps = 0.0;  ///< frames per unit simulated time
  std::int64_t frames = 0;
  ActiveTerms terms;
};

/// run.json's object: every field under its key, in a fixed order, plus the derived
/// ns_per_particle_step and peak_resident_bytes_per_particle. Numbers that are not finite
/// are null (JSON has no inf or nan).
nlohmann::ordered_json run_summary_json(const RunSummary& summary);

/// Writes run.json atomically: run_summary_json indented by 2, one top-level key a line,
/// doubles in the shortest form that reads back to the same bits, strings as UTF-8 (bytes
/// that are not UTF-8 become U+FFFD). Throws IoError.
void write_run_summary(const std::filesystem::path& path, const RunSummary& summary);

}  // namespace sph::io

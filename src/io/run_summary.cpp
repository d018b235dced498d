#include "run_summary.hpp"

#include <nlohmann/json.hpp>

#include "io_error.hpp"

namespace sph::io {

nlohmann::ordered_json run_summary_json(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["status"] = s.status;
  j["message"] = s.message;
  j["scene"] = s.scene_name;
  j["scene_file"] = s.scene_file;
  j["particles"] = s.particles;
  j["total_mass"] = s.total_mass;
  j["steps"] = s.steps;
  j["time"] = s.time;
  j["t_end"] = s.t_end;
  j["last_dt"] = s.last_dt;
  j["wall_seconds"] = s.wall_seconds;
  j["particle_steps_per_second"] = s.particle_steps_per_second;
  j["ns_per_particle_step"] =
      s.particle_steps_per_second > 0 ? 1e9 / s.particle_steps_per_second : 0.0;
  j["peak_resident_bytes"] = s.peak_resident_bytes;
  j["peak_resident_bytes_per_particle"] =
      s.particles > 0
          ? static_cast<double>(s.peak_resident_bytes) / static_cast<double>(s.particles)
          : 0.0;
  j["threads"] = s.threads;
  j["adaptive_threads"] = s.adaptive_threads;
  j["threads_at_end"] = s.threads_at_end;
  j["thread_changes"] = s.thread_changes;
  j["pair_sweeps"] = s.pair_sweeps;
  j["force_evaluations"] = s.force_evaluations;
  j["steps_with_force_violations"] = s.steps_with_force_violations;
  j["relative_energy_drift"] = s.relative_energy_drift;
  j["relative_momentum_drift"] = s.relative_momentum_drift;
  j["momentum_conserved"] = s.momentum_conserved;
  j["momentum_note"] = s.momentum_note;
  j["fps"] = s.fps;
  j["frames"] = s.frames;
  nlohmann::ordered_json& terms = j["active_terms"];
  terms["pressure"] = true;  // every run has the pressure term; the key stays for readers
  terms["artificial_viscosity"] = s.terms.artificial_viscosity;
  terms["laminar_viscosity"] = s.terms.laminar_viscosity;
  terms["continuity_density"] = s.terms.continuity_density;
  terms["adaptive_time_step"] = s.terms.adaptive_time_step;
  terms["walls"] = s.terms.walls;
  terms["gravity"] = s.terms.gravity;
  terms["particle_shifting"] = s.terms.particle_shifting;
  j["scene_toml"] = s.scene_toml;
  return j;
}

void write_run_summary(const std::filesystem::path& path, const RunSummary& summary) {
  // nlohmann writes non-finite numbers as null and, with `replace`, bytes that are not
  // UTF-8 (a path from the file system, say) as U+FFFD instead of throwing.
  const std::string text = run_summary_json(summary).dump(
      2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  write_file_atomically(path, text + "\n");
}

}  // namespace sph::io

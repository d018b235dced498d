#include "run_summary.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "io_error.hpp"

namespace sph::io {

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

namespace {
std::string number(double value) {
  if (!std::isfinite(value)) return "null";  // JSON has no inf or nan
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}
const char* boolean(bool value) {
  return value ? "true" : "false";
}
}  // namespace

void write_run_summary(const std::filesystem::path& path, const RunSummary& s) {
  std::ostringstream j;
  j << "{\n"
    << "  \"status\": " << json_string(s.status) << ",\n"
    << "  \"message\": " << json_string(s.message) << ",\n"
    << "  \"scene\": " << json_string(s.scene_name) << ",\n"
    << "  \"scene_file\": " << json_string(s.scene_file) << ",\n"
    << "  \"particles\": " << s.particles << ",\n"
    << "  \"total_mass\": " << number(s.total_mass) << ",\n"
    << "  \"steps\": " << s.steps << ",\n"
    << "  \"time\": " << number(s.time) << ",\n"
    << "  \"t_end\": " << number(s.t_end) << ",\n"
    << "  \"last_dt\": " << number(s.last_dt) << ",\n"
    << "  \"wall_seconds\": " << number(s.wall_seconds) << ",\n"
    << "  \"particle_steps_per_second\": " << number(s.particle_steps_per_second) << ",\n"
    << "  \"ns_per_particle_step\": "
    << number(s.particle_steps_per_second > 0 ? 1e9 / s.particle_steps_per_second : 0.0) << ",\n"
    << "  \"peak_resident_bytes\": " << s.peak_resident_bytes << ",\n"
    << "  \"peak_resident_bytes_per_particle\": "
    << number(s.particles > 0
                  ? static_cast<double>(s.peak_resident_bytes) / static_cast<double>(s.particles)
                  : 0.0)
    << ",\n"
    << "  \"threads\": " << s.threads << ",\n"
    << "  \"pair_sweeps\": " << json_string(s.pair_sweeps) << ",\n"
    << "  \"force_evaluations\": " << s.force_evaluations << ",\n"
    << "  \"steps_with_force_violations\": " << s.steps_with_force_violations << ",\n"
    << "  \"relative_energy_drift\": " << number(s.relative_energy_drift) << ",\n"
    << "  \"relative_momentum_drift\": " << number(s.relative_momentum_drift) << ",\n"
    << "  \"momentum_conserved\": " << boolean(s.momentum_conserved) << ",\n"
    << "  \"momentum_note\": " << json_string(s.momentum_note) << ",\n"
    << "  \"fps\": " << number(s.fps) << ",\n"
    << "  \"frames\": " << s.frames
    << ",\n"
    // Every run has the pressure term: run.json keeps the constant.
    << "  \"active_terms\": {\"pressure\": true"
    << ", \"artificial_viscosity\": " << boolean(s.terms.artificial_viscosity)
    << ", \"continuity_density\": " << boolean(s.terms.continuity_density)
    << ", \"adaptive_time_step\": " << boolean(s.terms.adaptive_time_step)
    << ", \"walls\": " << boolean(s.terms.walls) << ", \"gravity\": " << boolean(s.terms.gravity)
    << ", \"particle_shifting\": " << boolean(s.terms.particle_shifting) << "},\n"
    << "  \"scene_toml\": " << json_string(s.scene_toml) << "\n"
    << "}\n";
  write_file_atomically(path, j.str());
}

}  // namespace sph::io

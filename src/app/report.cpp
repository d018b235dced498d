#include "app/report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace sph::app {

Progress::Progress(bool enabled, double t_end, std::optional<long long> max_steps)
    : Progress(enabled, t_end, max_steps, stderr, isatty(STDERR_FILENO) != 0) {}

Progress::Progress(bool enabled, double t_end, std::optional<long long> max_steps, std::FILE* out,
                   bool terminal)
    : enabled_(enabled),
      t_end_(t_end),
      max_steps_(max_steps),
      out_(out),
      terminal_(terminal),
      last_(terminal ? -1.0 : 0.0) {}

void Progress::update(const sph::Simulation& sim, double elapsed, std::size_t particles) {
  update(static_cast<long long>(sim.step_count()), sim.time(), elapsed, particles);
}

void Progress::update(long long step, double time, double elapsed, std::size_t particles) {
  if (!enabled_ || elapsed - last_ < (terminal_ ? 0.5 : batch_interval)) return;
  last_ = elapsed;
  double fraction = time / t_end_;
  if (max_steps_ && *max_steps_ > 0) {
    fraction = std::max(fraction, static_cast<double>(step) / static_cast<double>(*max_steps_));
  }
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  const int eta_s = static_cast<int>(eta);
  if (!terminal_) {
    const int wall_s = static_cast<int>(elapsed);
    std::fprintf(
        out_, "sph-render: step %lld  t = %.4f / %.4f  %5.1f%%  ETA %02d:%02d  elapsed %02d:%02d\n",
        step, time, t_end_, 100.0 * fraction, eta_s / 60, eta_s % 60, wall_s / 60, wall_s % 60);
    std::fflush(out_);
    return;
  }
  std::fprintf(
      out_, "\rstep %lld  t = %.4f / %.4f  %5.1f%%  ETA %02d:%02d  %.2f M particle-steps/s ", step,
      time, t_end_, 100.0 * fraction, eta_s / 60, eta_s % 60,
      static_cast<double>(particles) * static_cast<double>(step) / std::max(elapsed, 1e-9) / 1e6);
  dirty_ = true;
}

void Progress::done() {
  if (dirty_) std::fprintf(out_, "\n");
  dirty_ = false;
}

void print_summary(const sph::io::RunSummary& summary, double dissipated_energy) {
  const auto particles = static_cast<double>(summary.particles);
  std::printf(
      "%s: %s, %lld particles, %lld steps to t = %.6g in %.2f s "
      "(%.3g particle-steps/s, %d threads; peak memory %.0f MB, %.0f bytes/particle)\n",
      summary.scene_name.c_str(), summary.status.c_str(), static_cast<long long>(summary.particles),
      static_cast<long long>(summary.steps), summary.time, summary.wall_seconds,
      summary.particle_steps_per_second, summary.threads,
      static_cast<double>(summary.peak_resident_bytes) / 1e6,
      particles > 0 ? static_cast<double>(summary.peak_resident_bytes) / particles : 0.0);
  std::printf(
      "  energy drift %.3e (relative), momentum drift %.3e, dissipated %.3e; "
      "force-bound violations in %lld of %lld steps\n",
      summary.relative_energy_drift, summary.relative_momentum_drift, dissipated_energy,
      static_cast<long long>(summary.steps_with_force_violations),
      static_cast<long long>(summary.steps));
  if (!summary.momentum_conserved) std::printf("  momentum %s\n", summary.momentum_note.c_str());
  if (summary.steps > 0 && 2 * summary.steps_with_force_violations > summary.steps) {
    std::printf(
        "  warning: most steps broke the force bound (S-25); lower time.cfl or set "
        "time.adaptive = true\n");
  }
}

}  // namespace sph::app

#pragma once
/// \file report.hpp
/// What a run says on the console: the progress line (stderr, on a terminal only) and the
/// end summary (stdout).

#include <cstddef>
#include <optional>
#include <string>

#include "io/run_summary.hpp"
#include "sph/simulation.hpp"

namespace sph::app {

/// "step N  t = ... / ...  P%  ETA mm:ss  R M particle-steps/s", rewritten in place at most
/// twice a second.
class Progress {
 public:
  Progress(bool enabled, double t_end, std::optional<long long> max_steps);
  void update(const sph::Simulation& sim, double elapsed, std::size_t particles);
  /// Ends the line, if one was drawn.
  void done();

 private:
  bool enabled_;
  double t_end_;
  std::optional<long long> max_steps_;
  double last_ = -1.0;
  bool dirty_ = false;
};

/// The end summary: status, size, speed, memory, drifts and warnings.
void print_summary(const sph::io::RunSummary& summary, double dissipated_energy);

}  // namespace sph::app

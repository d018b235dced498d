#pragma once
/// \file report.hpp
/// What a run says on the console: the progress line (stderr, on a terminal only) and the
/// end summary (stdout).

#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>

#include "io/run_summary.hpp"
#include "sph/simulation.hpp"

namespace sph::app {

/// The run's progress on stderr. On a terminal: "step N  t = ... / ...  P%  ETA mm:ss
/// R M particle-steps/s", rewritten in place at most twice a second. Elsewhere (a batch
/// log): a line "sph-render: step N  t = ... / ...  P%  ETA mm:ss  elapsed mm:ss" every
/// batch_interval seconds of wall time (none in a run shorter than that).
class Progress {
 public:
  static constexpr double batch_interval = 10.0;  ///< [s]

  /// Writes to stderr, as a terminal does if stderr is one.
  Progress(bool enabled, double t_end, std::optional<long long> max_steps);
  /// Writes to `out`, as a terminal does if `terminal`.
  Progress(bool enabled, double t_end, std::optional<long long> max_steps, std::FILE* out,
           bool terminal);
  void update(const sph::Simulation& sim, double elapsed, std::size_t particles);
  /// The same from the numbers: `step` steps to simulated time `time` in `elapsed` s.
  void update(long long step, double time, double elapsed, std::size_t particles);
  /// Ends the line, if one was drawn.
  void done();

 private:
  bool enabled_;
  double t_end_;
  std::optional<long long> max_steps_;
  std::FILE* out_;
  bool terminal_;
  double last_ = -1.0;
  bool dirty_ = false;
};

/// The end summary: status, size, speed, memory, drifts and warnings.
void print_summary(const sph::io::RunSummary& summary, double dissipated_energy);

}  // namespace sph::app

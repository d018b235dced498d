#pragma once
/// \file interrupt.hpp
/// SIGINT and SIGTERM during a run: the first one is noted (the step loop stops, writes a
/// checkpoint and exits 130 / 143), a second one ends the process at once.

namespace sph::app {

/// Installs the handlers for the scope's lifetime and clears any signal noted by an earlier
/// run in this process; the previous handlers come back when it ends.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
};

/// The signal noted since the scope began (SIGINT or SIGTERM), or 0.
int interrupt_signal();

}  // namespace sph::app

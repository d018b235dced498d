#pragma once
/// \file wait_policy.hpp
/// How OpenMP threads wait, for the programs' mains (sph-render, sph_bench).

#include <cstdlib>
#include <cstring>

#include <unistd.h>

namespace sph::app {

/// How long an OpenMP thread that waits at a barrier spins before it sleeps, in libgomp's
/// spin iterations (GOMP_SPINCOUNT; libgomp's own count where a team has more threads than
/// CPUs; about 15 us on the machine of docs/PERFORMANCE.md). libgomp's default, 300,000,
/// spins for milliseconds: on a core shared with other work the waiting thread then takes
/// the time of the thread it waits for, and a 2-thread run is slower than a 1-thread one.
/// Passive waiting (0) costs a wake-up of tens of microseconds at every barrier, most of the
/// 2-thread gain of a small run on a quiet machine; a short spin catches the barriers that
/// a quiet machine's threads reach together and sleeps through the rest
/// (docs/PERFORMANCE.md, "Under load").
inline constexpr const char* kSpinCount = "1000";

/// Restarts this process with GOMP_SPINCOUNT = kSpinCount when neither it nor
/// OMP_WAIT_POLICY is set. libgomp reads its waiting policy from the environment once, in a
/// library constructor that runs before main, so a setenv in main comes too late: it takes
/// a new process image (the same pid and arguments; a few milliseconds). Not under
/// valgrind, whose tools would not follow the exec; where the exec fails, the program goes
/// on with libgomp's default. Call it first in main, before any thread is started.
inline void restart_with_short_spin(char** argv) {
#if defined(_OPENMP) && defined(__linux__)
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) {
    return;
  }
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload != nullptr && std::strstr(preload, "vgpreload") != nullptr) return;
  if (setenv("GOMP_SPINCOUNT", kSpinCount, 0) != 0) return;
  execv("/proc/self/exe", argv);
  unsetenv("GOMP_SPINCOUNT");
#else
  (void)argv;
#endif
}

}  // namespace sph::app

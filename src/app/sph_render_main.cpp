// sph-render: advance a scene, write diagnostics.csv, run.json, particle dumps and (with
// the renderer) PNG frames and a video. The command is sph::app::sph_render (sph_app).
#include <cstdlib>
#include <cstring>

#include <unistd.h>

#include "app/sph_render.hpp"

namespace {

/// How long an OpenMP thread that waits at a barrier spins before it sleeps, in libgomp's
/// spin iterations (GOMP_SPINCOUNT; about 15 us on the machines of docs/PERFORMANCE.md).
/// libgomp's default, 300,000, spins for milliseconds: on a core shared with other work the
/// waiting thread then takes the time of the thread it waits for, and a 2-thread run is
/// slower than a 1-thread one. Passive waiting (0) costs a wake-up of tens of microseconds
/// at every barrier, most of the 2-thread gain of a small run on a quiet machine; a short
/// spin catches the barriers that a quiet machine reaches together and sleeps through the
/// rest (docs/PERFORMANCE.md, "Under load").
constexpr const char* kSpinCount = "1000";

/// Restarts this process with GOMP_SPINCOUNT = kSpinCount when neither it nor
/// OMP_WAIT_POLICY is set. libgomp reads its waiting policy from the environment once, in a
/// library constructor that runs before main, so setting it here takes a new process image
/// (the same pid and arguments). Not under valgrind, whose tools would not follow the exec;
/// where the exec fails, the run goes on with libgomp's default.
void restart_with_short_spin(char** argv) {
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

}  // namespace

int main(int argc, char** argv) {
  restart_with_short_spin(argv);
  return sph::app::sph_render(argc, argv);
}

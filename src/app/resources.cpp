#include "app/resources.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace sph::app {

// kBytesPerParticle, counted from the code (doubles are 8 bytes):
//   sph::Particles            10 doubles + id (4) + kind (1)                    85
//   Simulation                r, v, a, rho, drho/dt at a multi-stage step's start  64
//   reordering by cell        one scratch array at a time (8) + index, kind (5)  13
//   ForceEvaluator            p/rho^2 and the viscous heating                    16
//   NeighborGrid              sorted index, particle cell                        8
//   diagnostics, dumps        id map (4), 64 KiB text chunks                     4
// = 190 while running. A checkpoint adds a copy of the state and its encoding (170), and
// laying the lattice out grows vectors (85) before the run's arrays exist: 360 at most,
// rounded up to 384. Measured (bench/end_to_end.py, docs/PERFORMANCE.md): about 171 bytes
// per particle of peak RSS at a million particles with the default scene, 227 with the
// predictor-corrector and artificial viscosity, libraries and start-up included.

namespace {

std::optional<std::int64_t> meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::int64_t kib = 0;
  std::string unit;
  while (in >> key >> kib) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return kib * 1024;
  }
  return std::nullopt;
}

/// Bytes mapped by this process now (VmSize).
std::int64_t mapped_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmSize:", 0) == 0) {
      std::istringstream fields(line.substr(7));
      std::int64_t kib = 0;
      fields >> kib;
      return kib * 1024;
    }
  }
  return 0;
}

std::optional<std::int64_t> read_number(const char* path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text) || text == "max") return std::nullopt;
  try {
    return std::stoll(text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::string gib(std::int64_t bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f GiB", static_cast<double>(bytes) / (1 << 30));
  return buffer;
}

}  // namespace

std::optional<AvailableMemory> available_memory() {
  std::optional<AvailableMemory> best;
  const auto consider = [&](std::int64_t bytes, const char* source) {
    bytes = std::max<std::int64_t>(bytes, 0);
    if (!best || bytes < best->bytes) best = AvailableMemory{bytes, source};
  };
  if (const auto bytes = meminfo_available()) consider(*bytes, "MemAvailable");
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    consider(static_cast<std::int64_t>(limit.rlim_cur) - mapped_bytes(), "RLIMIT_AS");
  }
  if (const auto max = read_number("/sys/fs/cgroup/memory.max")) {
    const auto current = read_number("/sys/fs/cgroup/memory.current");
    consider(*max - current.value_or(0), "cgroup memory.max");
  }
  return best;
}

std::int64_t peak_resident_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::int64_t>(usage.ru_maxrss) * 1024;  // Linux: KiB
}

std::int64_t estimated_bytes(std::int64_t particles) {
  return kBaseBytes + particles * kBytesPerParticle;
}

std::string memory_refusal(std::int64_t particles,
                           const std::optional<AvailableMemory>& available) {
  if (!available) return "";
  const std::int64_t need = estimated_bytes(particles);
  if (need <= available->bytes) return "";
  return "the scene lays up to " + std::to_string(particles) + " particles, which need about " +
         gib(need) + " (" + std::to_string(kBytesPerParticle) + " bytes each); this machine has " +
         gib(available->bytes) + " available (" + available->source +
         "); increase particles.spacing or shrink domain.size";
}

}  // namespace sph::app

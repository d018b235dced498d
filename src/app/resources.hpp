#pragma once
/// \file resources.hpp
/// What a run will need of the machine, checked before it is allocated: a scene asking for
/// more particles than the memory holds is refused with the estimate, not killed later by
/// the kernel's out-of-memory killer.

#include <cstdint>
#include <optional>
#include <string>

namespace sph::app {

/// Bytes one particle costs a run at its peak, all of it counted (see resources.cpp).
inline constexpr std::int64_t kBytesPerParticle = 384;
/// What a run needs besides the particles (renderer, libraries, frame queue) [bytes].
inline constexpr std::int64_t kBaseBytes = std::int64_t{256} << 20;

/// Memory this process can still use [bytes], and where the figure comes from: the least of
/// /proc/meminfo's MemAvailable, the address-space limit (RLIMIT_AS, less what is mapped)
/// and the cgroup's memory.max (less memory.current). nullopt when none can be read.
struct AvailableMemory {
  std::int64_t bytes = 0;
  std::string source;  ///< "MemAvailable", "RLIMIT_AS" or "cgroup memory.max"
};
std::optional<AvailableMemory> available_memory();

/// The most memory this process has held resident so far (getrusage's ru_maxrss, the peak
/// RSS) [bytes]; 0 where it cannot be read.
std::int64_t peak_resident_bytes();

/// The estimate for `particles`: kBaseBytes + particles x kBytesPerParticle [bytes].
std::int64_t estimated_bytes(std::int64_t particles);

/// "" when `particles` fit in `available`, else the one-line refusal with the estimate.
std::string memory_refusal(std::int64_t particles, const std::optional<AvailableMemory>& available);

}  // namespace sph::app

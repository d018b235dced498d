#pragma once
/// \file parallel.hpp
/// OpenMP thread count helper (compiles to one thread without OpenMP).

#include <cstdint>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph {

/// Chunk sizes of the parallel loops' dynamic schedules (`schedule(dynamic, chunk)`): a
/// thread takes the next chunk when it is done with its last, so a thread that shares its
/// core with other work does less of the loop, rather than the others waiting for it at the
/// loop's end as with a static split (docs/PERFORMANCE.md, "Under load"). Every parallel
/// loop writes per-index results or reduces exactly (max, integer counts, fixed blocks), so
/// the schedule changes no bit. A chunk is large enough that taking it (one atomic
/// increment) costs nothing beside its work.
inline constexpr std::int64_t kIndexChunk = 4096;  ///< particles per chunk (streaming loops)
inline constexpr std::int64_t kCellChunk = 64;     ///< cells per chunk (per-cell gathers)

/// The thread count for a parallel region: `requested` if positive, else OpenMP's default.
inline int thread_count(int requested) {
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

}  // namespace sph

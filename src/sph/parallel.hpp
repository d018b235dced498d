#pragma once
/// \file parallel.hpp
/// OpenMP thread count helper and the work sharing of the parallel loops (compiles to one
/// thread without OpenMP).

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sph {

/// Chunk sizes of the parallel loops (ChunkQueue): large enough that taking a chunk (one
/// atomic compare-and-swap) costs nothing beside its work. Every parallel loop writes
/// per-index results or reduces exactly (max, integer counts, fixed blocks), so which
/// thread takes which chunk changes no bit.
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

/// The chunks of a parallel loop over [0, n), shared out so that each thread keeps to the
/// same part of the arrays from one loop to the next, and yet a thread slowed by other work
/// on its core is helped (docs/PERFORMANCE.md "Under load"). Of T threads, thread t owns
/// the chunks [t C / T, (t + 1) C / T) of the C chunks, the part a static schedule would
/// give it, and takes them from the front; once its own are done it takes the last chunk
/// left of another thread's part (from the back, farthest from where that owner works), and
/// so on until none is left. On a quiet machine each thread so does its own part, and the
/// data a loop writes stays in the cache of the core that the next loop reads it on (the
/// particles are in cell order, so a part of the indices is a band of rows: the pair
/// sweeps' rows are shared out the same way); under load the work moves to the free
/// thread as with a dynamic schedule. A thread that never calls run() just has its part
/// taken by the others. Each part is a pair (front, back) in one atomic word.
class ChunkQueue {
 public:
  /// `threads` (>= 1) parts of the chunks of `chunk` indices (>= 1) covering [0, n).
  /// (Its functions are always inlined: the pair sweeps' instruction-set copies use them
  /// and may define no function of namespace sph; tests/check_isa_object.sh.)
  [[gnu::always_inline]] ChunkQueue(std::int64_t n, std::int64_t chunk, int threads)
      : n_(std::max<std::int64_t>(n, 0)),
        chunk_(std::max<std::int64_t>(chunk, 1)),
        parts_(std::max(threads, 1)),
        part_(std::make_unique<Part[]>(static_cast<std::size_t>(parts_))) {
    // Front and back share a 64-bit word: at most 2^31 chunks (a larger chunk if need be).
    const std::int64_t most = std::int64_t{1} << 31;
    if ((n_ + chunk_ - 1) / chunk_ > most) chunk_ = (n_ + most - 1) / most;
    const std::int64_t chunks = (n_ + chunk_ - 1) / chunk_;
    for (int t = 0; t < parts_; ++t) {
      const std::int64_t front = chunks * t / parts_, back = chunks * (t + 1) / parts_;
      part_[static_cast<std::size_t>(t)].ends.store(pack(front, back), std::memory_order_relaxed);
    }
  }

  /// The next chunk [begin, end) for the calling thread of a parallel region; false when
  /// none is left. Over all the calls of all threads, every index is taken exactly once.
  [[gnu::always_inline]] bool take(std::int64_t& begin, std::int64_t& end) {
    std::int64_t chunk = 0;
    if (!next(thread_number() % parts_, chunk)) return false;
    begin = chunk * chunk_;
    end = std::min(n_, begin + chunk_);
    return true;
  }

  /// body(begin, end) for each chunk the calling thread takes (take()), until none is left.
  template <class Body>
  void run_chunks(Body&& body) {
    std::int64_t begin = 0, end = 0;
    while (take(begin, end))
      body(begin, end);
  }

  /// body(i) for each index of the chunks this thread takes (run_chunks).
  template <class Body>
  void run(Body&& body) {
    run_chunks([&](std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i)
        body(i);
    });
  }

 private:
  struct alignas(64) Part {  // a cache line each: the owners' updates do not contend
    std::atomic<std::uint64_t> ends{0};
  };
  [[gnu::always_inline]] static std::uint64_t pack(std::int64_t front, std::int64_t back) {
    return (static_cast<std::uint64_t>(front) << 32) | static_cast<std::uint64_t>(back);
  }
  [[gnu::always_inline]] static int thread_number() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
  }
  /// The next chunk for thread `self`: the front of its own part, else the back of the
  /// next part, in the order self + 1, self + 2, .., that has one left.
  [[gnu::always_inline]] bool next(int self, std::int64_t& chunk) {
    for (int k = 0; k < parts_; ++k) {
      std::atomic<std::uint64_t>& ends = part_[static_cast<std::size_t>((self + k) % parts_)].ends;
      std::uint64_t e = ends.load(std::memory_order_relaxed);
      for (;;) {
        const auto front = static_cast<std::int64_t>(e >> 32);
        const auto back = static_cast<std::int64_t>(e & 0xffffffffu);
        if (front >= back) break;
        const std::uint64_t taken = k == 0 ? pack(front + 1, back) : pack(front, back - 1);
        if (ends.compare_exchange_weak(e, taken, std::memory_order_relaxed)) {
          chunk = k == 0 ? front : back - 1;
          return true;
        }
      }
    }
    return false;
  }

  std::int64_t n_;
  std::int64_t chunk_;
  int parts_;
  std::unique_ptr<Part[]> part_;
};

/// body(i) for every i in [0, n) on thread_count(threads) threads, in chunks of `chunk`
/// shared by a ChunkQueue. For element-wise updates, whose result depends on neither the
/// number of threads nor which thread does what.
template <class Body>
void parallel_for(std::int64_t n, int threads, std::int64_t chunk, Body&& body) {
  const int team = thread_count(threads);
  ChunkQueue queue(n, chunk, team);
#pragma omp parallel num_threads(team)
  queue.run(body);
}

}  // namespace sph

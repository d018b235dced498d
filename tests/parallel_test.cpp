// ChunkQueue (src/sph/parallel.hpp): the work sharing of every parallel loop. The bits of a
// run do not depend on it only if each index is taken exactly once, whatever the number
// of threads, the sizes and who calls; and the point of it, a thread that keeps to its own
// part of the arrays, holds only if a thread alone in its part takes that part in order.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <vector>

#include "sph/parallel.hpp"

namespace {

using sph::ChunkQueue;

// Every index of [0, n) exactly once, on `threads` OpenMP threads with `parts` parts (a
// team smaller than its parts leaves some parts to be taken by the others).
std::vector<int> taken_counts(std::int64_t n, std::int64_t chunk, int parts, int threads) {
  std::vector<std::atomic<int>> count(static_cast<std::size_t>(n));
  ChunkQueue queue(n, chunk, parts);
#pragma omp parallel num_threads(threads)
  queue.run([&](std::int64_t i) { count[static_cast<std::size_t>(i)].fetch_add(1); });
  std::vector<int> out;
  out.reserve(count.size());
  for (const auto& c : count)
    out.push_back(c.load());
  return out;
}

TEST(ChunkQueue, EveryIndexExactlyOnce) {
  for (const std::int64_t n : {0, 1, 7, 4096, 4097, 100003}) {
    for (const std::int64_t chunk : {1, 3, 64, 4096}) {
      for (const int parts : {1, 2, 3, 5}) {
        for (const int threads : {1, 2, 3}) {
          const std::vector<int> count = taken_counts(n, chunk, parts, threads);
          std::int64_t wrong = 0;
          for (const int c : count)
            wrong += c != 1 ? 1 : 0;
          EXPECT_EQ(wrong, 0) << "n " << n << " chunk " << chunk << " parts " << parts
                              << " threads " << threads;
        }
      }
    }
  }
}

// One caller alone (the others never come, as when a team is smaller than asked, or slow):
// it does its own part front to back, then takes the rest from the other parts' backs.
TEST(ChunkQueue, ALoneCallerTakesItsOwnPartInOrderThenTheRest) {
  const std::int64_t n = 40, chunk = 4;  // 10 chunks; thread 0's part: chunks 0 .. 4
  ChunkQueue queue(n, chunk, 2);
  std::vector<std::int64_t> begins;
  queue.run_chunks([&](std::int64_t begin, std::int64_t end) {
    EXPECT_EQ(end - begin, chunk);
    begins.push_back(begin);
  });
  const std::vector<std::int64_t> expected = {0, 4, 8, 12, 16, 36, 32, 28, 24, 20};
  EXPECT_EQ(begins, expected);
}

// The last chunk is short, and a chunk larger than n is the whole range once.
TEST(ChunkQueue, ChunkEdges) {
  ChunkQueue short_tail(10, 4, 1);
  std::vector<std::int64_t> ends;
  short_tail.run_chunks([&](std::int64_t, std::int64_t end) { ends.push_back(end); });
  EXPECT_EQ(ends, (std::vector<std::int64_t>{4, 8, 10}));
  ChunkQueue whole(5, 100, 3);
  int calls = 0;
  whole.run_chunks([&](std::int64_t begin, std::int64_t end) {
    EXPECT_EQ(begin, 0);
    EXPECT_EQ(end, 5);
    ++calls;
  });
  EXPECT_EQ(calls, 1);
}

// parallel_for as the loops use it: element-wise, each element written once.
TEST(ChunkQueue, ParallelForWritesEveryElementOnce) {
  std::vector<int> v(50000, 0);
  sph::parallel_for(static_cast<std::int64_t>(v.size()), 3, 1000,
                    [&](std::int64_t i) { v[static_cast<std::size_t>(i)] += 1; });
  for (std::size_t i = 0; i < v.size(); ++i)
    ASSERT_EQ(v[i], 1) << i;
}

}  // namespace

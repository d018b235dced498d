// The pair sweeps (pair_sweeps.hpp), included once per instruction set by
// pair_sweeps_<isa>.cpp with SPH_SWEEP_ISA naming the namespace. Everything here but the
// three entry points has internal linkage, so that no function compiled for one instruction
// set can stand in for another's at link time (tests/check_isa_object.sh checks the
// object files).

#include <array>
#include <cmath>
#include <type_traits>
// GCC 12's AVX-512 intrinsics (reached through std::experimental::simd with -march=native)
// trip a false -Wmaybe-uninitialized inside the compiler's own header.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <experimental/simd>
#pragma GCC diagnostic pop
#ifdef __AVX512F__
#include <immintrin.h>
#endif
#include <tuple>

#include "pair_sweeps.hpp"
#include "parallel.hpp"
#include "spline_pieces.hpp"

#ifndef SPH_SWEEP_ISA
#error "define SPH_SWEEP_ISA before including pair_sweeps.inl"
#endif

namespace sph::sweeps::SPH_SWEEP_ISA {

namespace {

/// A row group's ChunkQueue (for_each_cell_forward): a type of this file's own, so that the
/// std::vector functions GCC compiles for it here have internal linkage
/// (tests/check_isa_object.sh).
struct RowQueue final : ChunkQueue {
  using ChunkQueue::ChunkQueue;
};

/// Runs body(cell) for every cell, row by row in the grid's row groups (NeighborGrid::
/// row_groups): the rows of one group on all threads at once (their forward stencils
/// write disjoint rows), the groups one after another, and the cells of a row in order.
/// So each particle's entries receive the same additions in the same order for any
/// number of threads and any schedule. The rows of a group are shared by a ChunkQueue
/// (parallel.hpp), one row a chunk: each thread sweeps the band of rows a static schedule
/// would give it, the band of particle indices the per-particle loops give it too (the
/// particles are in cell order), unless another thread is done with its own first and
/// takes rows from the far end of the band; so a thread whose core is shared with other work
/// sweeps fewer rows instead of holding the others at the group's barrier
/// (docs/PERFORMANCE.md, "Under load").
/// body(cell, forward stencil of cell) is called for every cell; the stencil is computed
/// at a row's ends and advanced by one cell elsewhere (NeighborGrid::stencil_advances).
/// Each thread calls its own copy of `body`: a body that captures its pointers and
/// constants by value then holds them in registers, rather than reloading them through
/// references at every pair.
template <class Body>
void for_each_cell_forward(const NeighborGrid& grid, int threads, const Body& body) {
  const int cells_x = grid.cells_x();
  const int team = thread_count(threads);
  const std::vector<std::vector<int>>& groups = grid.row_groups();
  std::vector<RowQueue> queues;
  queues.reserve(groups.size());
  for (const std::vector<int>& rows : groups)
    queues.emplace_back(static_cast<std::int64_t>(rows.size()), 1, team);
#pragma omp parallel num_threads(team)
  {
    Body local = body;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::vector<int>& rows = groups[g];
      std::int64_t begin = 0, end = 0;
      while (queues[g].take(begin, end)) {  // not a lambda: `local` stays this thread's own
        for (std::int64_t k = begin; k < end; ++k) {
          const int cy = rows[static_cast<std::size_t>(k)];
          Stencil stencil;
          for (int cx = 0; cx < cells_x; ++cx) {
            const auto cell = static_cast<std::uint32_t>(cy * cells_x + cx);
            if (cx > 0 && grid.stencil_advances(cx)) {
              stencil.advance();
            } else {
              stencil = grid.forward_stencil(cell);
            }
            local(cell, stencil);
          }
        }
      }
#pragma omp barrier
    }
  }
}

/// Calls pair_loop(j0, j1, shift_x, shift_y) for the forward neighbours j of particle i
/// in `cell` (NeighborGrid::forward_stencil): the first segment, which begins with the
/// cell itself, from i + 1, so each pair comes once.
template <class PairLoop>
[[gnu::always_inline]] inline void for_each_forward_segment(const Stencil& stencil,
                                                            const std::uint32_t* start,
                                                            std::uint32_t i, PairLoop&& pair_loop) {
  bool first = true;
  for (const StencilSegment& s : stencil) {
    const std::uint32_t j0 = first ? i + 1 : start[s.first_cell];
    first = false;
    pair_loop(j0, start[s.last_cell + 1], s.shift_x, s.shift_y);
  }
}

// The pair loops run on blocks of four neighbours (std::experimental::simd, libstdc++'s
// Parallelism TS 2): one AVX2 register of four lanes, or on baseline x86-64 two SSE2
// registers of two, the low pair's terms computed before the high pair's (a block as one
// value of two registers each needed twice the registers: docs/PERFORMANCE.md). Either way
// lane k of a particle's sums adds the same terms in the same order, and the lanes are
// summed as (l0 + l1) + (l2 + l3) at the end: the same bits. The rest of a segment goes as
// one more block (for_each_block), or one neighbour at a time in a segment shorter than a
// block; one body, written once for T = Vector and T = double.
namespace stdx = std::experimental;
constexpr std::uint32_t kBlock = 4;
#ifdef __AVX2__
using Vector = stdx::simd<double, stdx::simd_abi::deduce_t<double, 4>>;
#else
using Vector = stdx::simd<double, stdx::simd_abi::deduce_t<double, 2>>;
#endif
constexpr std::uint32_t kWidth = static_cast<std::uint32_t>(Vector::size());
constexpr std::uint32_t kParts = kBlock / kWidth;  // registers per block: 1 or 2
static_assert(kWidth * kParts == kBlock);

/// The register of a block (0 .. kParts - 1) a vector body call works on.
template <std::uint32_t kPart>
struct Part {
  static constexpr std::uint32_t index = kPart;
};

[[gnu::always_inline]] inline double sqrt_of(double a) {
  return std::sqrt(a);
}
[[gnu::always_inline]] inline Vector sqrt_of(const Vector& a) {
  return stdx::sqrt(a);
}
[[gnu::always_inline]] inline double max_of(double a, double b) {
  return std::max(a, b);
}
[[gnu::always_inline]] inline Vector max_of(const Vector& a, const Vector& b) {
  return stdx::max(a, b);
}
[[gnu::always_inline]] inline double min_of(double a, double b) {
  return std::min(a, b);
}
[[gnu::always_inline]] inline Vector min_of(const Vector& a, const Vector& b) {
  return stdx::min(a, b);
}
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
  if constexpr (std::is_same_v<T, double>) {
    return *p;
  } else {
    return T(p, stdx::element_aligned);
  }
}
[[gnu::always_inline]] inline void store(double* p, double v) {
  *p = v;
}
[[gnu::always_inline]] inline void store(double* p, const Vector& v) {
  v.copy_to(p, stdx::element_aligned);
}

/// A pair term's entry of neighbour j (one lane, or the block of lanes from j) in the body
/// of a pair loop, and the additions to it: load, add and store, in that order.
template <class T>
[[gnu::always_inline]] inline T load(const double* p, std::uint32_t j) {
  return load<T>(p + j);
}
template <class T>
[[gnu::always_inline]] inline void add_to(double* p, std::uint32_t j, const T& v) {
  store(p + j, load<T>(p + j) + v);
}
template <class T>
[[gnu::always_inline]] inline void subtract_from(double* p, std::uint32_t j, const T& v) {
  store(p + j, load<T>(p + j) - v);
}

#ifdef __AVX512F__
// With AVX-512, two blocks of four go through a body together, as the two halves of one
// register of eight (BlockSink): the arithmetic is lane by lane, as for one block at a
// time, but each instruction does eight lanes, not four (on the AMD EPYC Zen 5 of
// docs/PERFORMANCE.md a vsqrtpd or vdivpd on eight doubles costs what one on four does).
// The two blocks' sums and their entries of j then receive their terms in the order they
// would one block after the other, so the bits are the other copies'.
#define SPH_PAIRED_BLOCKS 1
using Vector8 = stdx::simd<double, stdx::simd_abi::deduce_t<double, 8>>;
static_assert(Vector8::size() == 2 * kBlock && kParts == 1);

/// The two blocks of a paired body call: the first (the low four lanes) from `low`, the
/// second from `high`. They may overlap (a segment's last block, whose overlapping lanes
/// are outside the support and add zero), so their entries are added to low first.
struct BlockPair {
  std::uint32_t low, high;
};

// The halves by GCC's vector shuffles, not the intrinsics: _mm512_castpd256_pd512 and
// _mm512_extractf64x4_pd start from _mm256_undefined_pd(), which GCC 12 reports as used
// uninitialized (-Wuninitialized) in the sanitized build.
[[gnu::always_inline]] inline Vector8 concat_of(const Vector& low, const Vector& high) {
  const __m256d a = static_cast<__m256d>(low), b = static_cast<__m256d>(high);
  return Vector8(static_cast<__m512d>(__builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7)));
}
[[gnu::always_inline]] inline Vector low_of(const Vector8& v) {
  const __m512d a = static_cast<__m512d>(v);
  return Vector(static_cast<__m256d>(__builtin_shufflevector(a, a, 0, 1, 2, 3)));
}
[[gnu::always_inline]] inline Vector high_of(const Vector8& v) {
  const __m512d a = static_cast<__m512d>(v);
  return Vector(static_cast<__m256d>(__builtin_shufflevector(a, a, 4, 5, 6, 7)));
}
[[gnu::always_inline]] inline Vector8 sqrt_of(const Vector8& a) {
  return stdx::sqrt(a);
}
[[gnu::always_inline]] inline Vector8 max_of(const Vector8& a, const Vector8& b) {
  return stdx::max(a, b);
}
[[gnu::always_inline]] inline Vector8 min_of(const Vector8& a, const Vector8& b) {
  return stdx::min(a, b);
}
/// Two blocks of four one after the other: the eight lanes from j.
struct BlockSpan {
  std::uint32_t j;
};
template <class T>
[[gnu::always_inline]] inline T load(const double* p, BlockSpan j) {
  static_assert(std::is_same_v<T, Vector8>);
  return Vector8(p + j.j, stdx::element_aligned);
}
[[gnu::always_inline]] inline void add_to(double* p, BlockSpan j, const Vector8& v) {
  (load<Vector8>(p, j) + v).copy_to(p + j.j, stdx::element_aligned);
}
[[gnu::always_inline]] inline void subtract_from(double* p, BlockSpan j, const Vector8& v) {
  (load<Vector8>(p, j) - v).copy_to(p + j.j, stdx::element_aligned);
}
template <class T>
[[gnu::always_inline]] inline T load(const double* p, BlockPair j) {
  static_assert(std::is_same_v<T, Vector8>);
  return concat_of(load<Vector>(p + j.low), load<Vector>(p + j.high));
}
[[gnu::always_inline]] inline void add_to(double* p, BlockPair j, const Vector8& v) {
  add_to(p, j.low, low_of(v));
  add_to(p, j.high, high_of(v));
}
[[gnu::always_inline]] inline void subtract_from(double* p, BlockPair j, const Vector8& v) {
  subtract_from(p, j.low, low_of(v));
  subtract_from(p, j.high, high_of(v));
}
#endif

/// The four lanes of a block's sums (one value per register) in a fixed order, the same for
/// every instruction set: (l0 + l1) + (l2 + l3).
template <class Sums, class Member>
[[gnu::always_inline]] inline double sum_of(const std::array<Sums, kParts>& parts, Member member) {
  if constexpr (kParts == 1) {
    const Vector& v = parts[0].*member;
    return (v[0] + v[1]) + (v[2] + v[3]);
  } else {
    const Vector &low = parts[0].*member, &high = parts[1].*member;
    return (low[0] + low[1]) + (high[0] + high[1]);
  }
}

/// body(j, part, dx, dy, r2) for the neighbours j in [j0, j1) inside the kernel's support,
/// with the separation (dx, dy) = (x_i - x_j) - shift and r2 = |.|^2: blocks of four from
/// j as kParts calls with T = Vector (part = Part<k>, from j + k kWidth). A block whose four
/// r2 are all >= skip_r2 is skipped; skip_r2 is (2h)^2 with a relative margin of 1e-12, so a
/// skipped pair has q > 2 beyond rounding, adds exactly zero, and the skip changes no bit of
/// a sum. The last 1 to 3 neighbours of a segment of four or more go as one more block, the
/// segment's last four, whose first lanes (neighbours a block before took) have r2 set to
/// 4 skip_r2: outside the support, they add exactly zero (a zero to i's lanes, and to j's
/// entries of this segment's own particles, which no other thread writes meanwhile). Only
/// a segment shorter than four goes one neighbour at a time with T = double (part = 0.0):
/// a block there would load and store particles outside the segment.
template <bool kPaired = true, class Sink, class Body>
[[gnu::always_inline]] inline void for_each_block(std::uint32_t j0, std::uint32_t j1,
                                                  const double* x, const double* y, double xi,
                                                  double yi, double sx, double sy, double skip_r2,
                                                  Sink& sink, const Body& body) {
  // The four r2 of the block at j, lanes of index < done (0 .. 3) outside the support; true
  // when the block is all outside.
  auto separations = [&](std::uint32_t j, std::uint32_t done, std::array<Vector, kParts> & dx,
                         std::array<Vector, kParts> & dy, std::array<Vector, kParts> & r2)
      __attribute__((always_inline)) {
    bool outside = true;
    for (std::uint32_t k = 0; k < kParts; ++k) {
      dx[k] = (xi - load<Vector>(x + j + k * kWidth)) - sx;
      dy[k] = (yi - load<Vector>(y + j + k * kWidth)) - sy;
      r2[k] = dx[k] * dx[k] + dy[k] * dy[k];
      if (done > 0) {
        const Vector lane([k](auto l) { return static_cast<double>(k * kWidth + l); });
        stdx::where(lane < Vector(static_cast<double>(done)), r2[k]) = Vector(4.0 * skip_r2);
      }
      outside = outside & stdx::all_of(r2[k] >= Vector(skip_r2));
    }
    return outside;
  };
  std::uint32_t j = j0;
#ifdef SPH_PAIRED_BLOCKS
  if constexpr (kPaired) {
    // Two whole blocks a call while there are two, on eight lanes: skipped when all eight are
    // outside (a block of four all outside, which the other copies skip, adds only zeros here).
    for (; j1 - j >= 2 * kBlock; j += 2 * kBlock) {
      const Vector8 dx = (xi - load<Vector8>(x, BlockSpan{j})) - sx;
      const Vector8 dy = (yi - load<Vector8>(y, BlockSpan{j})) - sy;
      const Vector8 r2 = dx * dx + dy * dy;
      if (stdx::all_of(r2 >= Vector8(skip_r2))) continue;
      sink.pair(BlockSpan{j}, dx, dy, r2, body);
    }
    if (j == j1) return;
    if (j > j0 && j1 - j > kBlock) {
      // After a pair, one whole block and the segment's last four as one call: the last
      // four's lanes that the whole block took (the first j + kBlock - last) are outside.
      // (In a segment of 5 to 7, as on a square lattice at h/dx 1.3, the two blocks of four
      // below were faster: docs/performance/notes.md "AVX-512".)
      const std::uint32_t last = j1 - kBlock;
      const BlockPair at{j, last};
      const Vector8 dx = (xi - load<Vector8>(x, at)) - sx, dy = (yi - load<Vector8>(y, at)) - sy;
      Vector8 r2 = dx * dx + dy * dy;
      const Vector8 lane([](auto l) { return static_cast<double>(l); });
      stdx::where(lane >= Vector8(static_cast<double>(kBlock)) &&
                      lane < Vector8(static_cast<double>(2 * kBlock + j - last)),
                  r2) = Vector8(4.0 * skip_r2);
      if (stdx::all_of(r2 >= Vector8(skip_r2))) return;
      sink.pair(at, dx, dy, r2, body);
      return;
    }
  }
#endif
  for (; j < j1 && j1 - j >= kBlock; j += kBlock) {
    std::array<Vector, kParts> dx, dy, r2;
    if (separations(j, 0, dx, dy, r2)) continue;
    sink.one(j, dx, dy, r2, body);
  }
  if (j == j1) return;
  if (j1 - j0 >= kBlock) {
    const std::uint32_t last = j1 - kBlock;
    std::array<Vector, kParts> dx, dy, r2;
    if (separations(last, j - last, dx, dy, r2)) return;
    sink.one(last, dx, dy, r2, body);
    return;
  }
  for (; j < j1; ++j) {
    const double dx = (xi - x[j]) - sx, dy = (yi - y[j]) - sy;
    const double r2 = dx * dx + dy * dy;
    if (r2 >= skip_r2) continue;
    body(j, 0.0, dx, dy, r2);
  }
}

/// The part tag of a paired body call (BlockSink): the sums of its eight lanes.
template <class Wide>
struct Paired {
  Wide* sums;
};

/// The sums a body call adds to: the register's set for a vector call, the scalar set
/// for a scalar one, a paired call's own (BlockSink).
template <class PartTag, class Vectors, class Scalar>
[[gnu::always_inline]] inline auto& part_of(PartTag tag, Vectors& vector_parts,
                                            Scalar& scalar_part) {
  if constexpr (std::is_same_v<PartTag, double>) {
    return scalar_part;
  } else if constexpr (requires { tag.sums; }) {
    return *tag.sums;
  } else {
    return vector_parts[PartTag::index];
  }
}

/// Where a particle's blocks go (for_each_block): to the pair loop's body, and then, for a
/// call on eight lanes, to the particle's sums. `Sums` are its sets of lane sums
/// (std::array<S<Vector>, kParts>, S one of the Sum structs below). one(): a block of four
/// as kParts calls (Part<k>). pair() (with AVX-512, SPH_PAIRED_BLOCKS): two blocks of four
/// as one call on eight lanes, the first block the low half (BlockPair); the body adds its
/// terms to a zeroed set of eight-lane sums (Paired), which are then added to the
/// particle's as (sum + low half) + high half, so the particle's sums take the two blocks'
/// terms in the order one block after the other would. That needs each sum added to at
/// most once per body call (x + (0 + t) is x + t, but ((x + a) + b) is not x + (a + b)):
/// every body below adds one term to each of its sums.
template <class Sums>
class BlockSink {
 public:
  explicit BlockSink(Sums& sums) : sums_(sums) {}

  template <class Body>
  [[gnu::always_inline]] void one(std::uint32_t j, const std::array<Vector, kParts>& dx,
                                  const std::array<Vector, kParts>& dy,
                                  const std::array<Vector, kParts>& r2, const Body& body) {
    body(j, Part<0>{}, dx[0], dy[0], r2[0]);
    if constexpr (kParts == 2) body(j + kWidth, Part<1>{}, dx[1], dy[1], r2[1]);
  }

#ifdef SPH_PAIRED_BLOCKS
  template <class At, class Body>
  [[gnu::always_inline]] void pair(At at, const Vector8& dx, const Vector8& dy, const Vector8& r2,
                                   const Body& body) {
    Wide pair{};
    body(at, Paired<Wide>{&pair}, dx, dy, r2);
    std::apply(
        [&](auto&... sum) {
          std::apply(
              [&](const auto&... half) { ((sum = (sum + low_of(half)) + high_of(half)), ...); },
              pair.tie());
        },
        sums_[0].tie());
  }
#endif

 private:
  [[maybe_unused]] Sums& sums_;
#ifdef SPH_PAIRED_BLOCKS
  template <class S>
  struct Widened;
  template <template <class> class S>
  struct Widened<S<Vector>> {
    using type = S<Vector8>;
  };
  using Wide = typename Widened<typename Sums::value_type>::type;
#endif
};

/// The mass of j in a pair term: 1 when all are equal (kUniform; multiplied in afterwards).
template <bool kUniform, class T, class Index>
[[gnu::always_inline]] inline T mass_of(const double* mass, Index j) {
  if constexpr (kUniform) {
    return T(1.0);
  } else {
    return load<T>(mass, j);
  }
}

/// Per-particle sums of the pair loops, one set per register of a block and one for the
/// scalar rest: the density sweep's, and the force sweep's.
template <class T>
struct Sum {
  T value = T(0.0);
  auto tie() { return std::tie(value); }
};
template <class T>
struct PairSums {
  T ax = T(0.0), ay = T(0.0), rate = T(0.0), heat = T(0.0);
  auto tie() { return std::tie(ax, ay, rate, heat); }
};

/// (S-11) rho_i = sum_j m_j W_ij, each pair once: W_ij = W_ji adds m_j W to rho_i and
/// m_i W to rho_j. Summed as sum m f(q) (the caller adds the self term and sigma/h^2), f
/// the kernel's Shape (spline_pieces.hpp).
template <class Shape, bool kUniform>
void density_impl(const DensityPairs& in) {
  const double h = in.smoothing_length;
  const double inv_h = 1.0 / h;
  const double skip_r2 = 4.0 * h * h * (1.0 + 1e-12);  // for_each_block()
  const double* x = in.x;
  const double* y = in.y;
  const double* mass = in.mass;
  double* __restrict sum = in.sum;
  const std::uint32_t* start = in.grid->cell_start().data();
  for_each_cell_forward(
      *in.grid,
      in.threads, [=](std::uint32_t cell, const Stencil& stencil) __attribute__((always_inline)) {
        for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
          const double xi = x[i], yi = y[i], mi = kUniform ? 1.0 : mass[i];
          std::array<Sum<Vector>, kParts> vector_sums{};
          Sum<double> scalar_sum;
          const auto body = [&](auto j, auto part, auto, auto, auto r2)
              __attribute__((always_inline)) {
            using T = decltype(r2);
            const T w = Shape::value(sqrt_of(r2) * inv_h);
            part_of(part, vector_sums, scalar_sum).value += mass_of<kUniform, T>(mass, j) * w;
            add_to(sum, j, mi * w);
          };
          BlockSink sink(vector_sums);
          for_each_forward_segment(
              stencil, start, i, [&](std::uint32_t j0, std::uint32_t j1, double sx, double sy) {
                for_each_block(j0, j1, x, y, xi, yi, sx, sy, skip_r2, sink, body);
              });
          sum[i] += sum_of(vector_sums, &Sum<Vector>::value) + scalar_sum.value;
        }
      });
}

/// The pair sweep of the momentum equation, each pair once: for i < j (in the forward
/// stencil) with g = grad_i W_ij and T = P_i + P_j (+ Pi_ij), P = (p - pb)/rho^2,
///   a_i -= m_j T g,  a_j += m_i T g       (Monaghan 1992 eq. 3.3; grad_j W_ji = -g),
/// which conserves momentum pair by pair, and for continuity density (S-3)
///   d rho_i/dt += m_j v_ij . g,  d rho_j/dt += m_i v_ij . g   (v_ji . grad_j W_ji = v_ij . g),
/// with kDiffusion (continuity only) the density diffusion of ForcePairs::diffusion (with
/// kGradient Antuono's gradients G read per pair, else G = 0 and no gradient is loaded), and
/// the viscous terms of kViscous (ForcePairs::viscosity).
template <class Shape, Viscosity kViscous, bool kContinuity, bool kDiffusion, bool kGradient,
          bool kUniform>
void force_impl(const ForcePairs& in) {
  static_assert(kContinuity || !kDiffusion);
  static_assert(kDiffusion || !kGradient);
  constexpr bool kArtificial = kViscous == Viscosity::artificial || kViscous == Viscosity::both;
  constexpr bool kLaminar = kViscous == Viscosity::laminar || kViscous == Viscosity::both;
  constexpr bool kViscosity = kArtificial || kLaminar;
  // The heating per pair: the viscous terms' without diffusion; with it none (ForcePairs::
  // heating: the caller takes the whole heating from the rates).
  constexpr bool kPairHeat = kViscosity && !kDiffusion;
  const double h = in.smoothing_length;
  const double inv_h = 1.0 / h;
  // grad_i W_ij = F(r) (r_i - r_j), F = sigma/h^3 f'(q) / r (METHOD.md "Kernel").
  const double gradient_norm = Shape::kSigma / (h * h * h);
  const double diffusion = in.diffusion;
  const double two_kx = 2.0 * in.hydrostatic_x, two_ky = 2.0 * in.hydrostatic_y;
  // Without gradients C 2 k, whole; with them 2 k, C multiplied in per pair (ForcePairs).
  const double diffusion_kx = kGradient ? two_kx : diffusion * two_kx;
  const double diffusion_ky = kGradient ? two_ky : diffusion * two_ky;
  const double *gradient_x = in.density_gradient_x, *gradient_y = in.density_gradient_y;
  const double* inverse_density = in.inverse_density;
  const double* diffusion_density = in.diffusion_density;
  const double skip_r2 = 4.0 * h * h * (1.0 + 1e-12);  // for_each_block()
  const double eta2_h2 = in.eta2 * h * h;
  const double alpha_c = in.alpha_c;
  const double beta = in.beta;
  const double nu = in.kinematic_viscosity;
  // Morris et al. (1997) eq. 8's singularity guard eta_l^2 h^2 (theirs: 0.01 h^2).
  const double laminar_guard = in.laminar_eta2 * h * h;
  const double *x = in.x, *y = in.y, *vx = in.vx, *vy = in.vy, *mass = in.mass;
  const double *density = in.density, *p_over_rho2 = in.p_over_rho2;
  double* __restrict ax = in.ax;
  double* __restrict ay = in.ay;
  double* __restrict density_rate = in.density_rate;
  double* __restrict heating = in.heating;
  const std::uint32_t* start = in.grid->cell_start().data();
  for_each_cell_forward(
      *in.grid,
      in.threads, [=](std::uint32_t cell, const Stencil& stencil) __attribute__((always_inline)) {
        for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
          const double xi = x[i], yi = y[i], mi = kUniform ? 1.0 : mass[i];
          const double pi_over_rho2 = p_over_rho2[i];
          [[maybe_unused]] const double vxi = kViscosity || kContinuity ? vx[i] : 0.0;
          [[maybe_unused]] const double vyi = kViscosity || kContinuity ? vy[i] : 0.0;
          [[maybe_unused]] const double rhoi = kViscosity ? density[i] : 0.0;
          [[maybe_unused]] const double inv_rhoi = kDiffusion ? inverse_density[i] : 0.0;
          [[maybe_unused]] const double ai = kDiffusion ? diffusion_density[i] : 0.0;
          // 2 k + G_i (G_j added per pair) with kGradient, else C 2 k (G = 0).
          [[maybe_unused]] const double gxi =
              kGradient ? gradient_x[i] + diffusion_kx : diffusion_kx;
          [[maybe_unused]] const double gyi =
              kGradient ? gradient_y[i] + diffusion_ky : diffusion_ky;
          std::array<PairSums<Vector>, kParts> vector_sums{};
          PairSums<double> scalar_sums;
          const auto body = [&](auto j, auto part, auto dx, auto dy, auto r2)
              __attribute__((always_inline)) {
            using T = decltype(r2);
            auto& sums = part_of(part, vector_sums, scalar_sums);
            const T r = sqrt_of(r2);
            const T f = Shape::gradient_factor(r, r * inv_h, gradient_norm, inv_h);
            const T mj = mass_of<kUniform, T>(mass, j);
            const T pj_over_rho2 = load<T>(p_over_rho2, j);
            T term = pi_over_rho2 + pj_over_rho2;
            // The laminar term's parts of i's sums, added below with the others' (one
            // addition to each sum a call: BlockSink).
            [[maybe_unused]] T laminar_x{}, laminar_y{}, laminar_heat{};
            if constexpr (kViscosity || kContinuity) {
              const T dvx = vxi - load<T>(vx, j), dvy = vyi - load<T>(vy, j);
              [[maybe_unused]] const T v_dot_r = dvx * dx + dvy * dy;
              [[maybe_unused]] const T v_dot_grad = f * v_dot_r;
              if constexpr (kLaminar) {
                // Morris, Fox & Zhu (1997) eq. 8 with mu = rho nu (ForcePairs::
                // kinematic_viscosity): K v_ij with r_ij . grad_i W_ij = f r^2,
                // K = nu (rho_i + rho_j) f r^2 / (rho_i rho_j (r^2 + eta_l^2 h^2)) <= 0,
                // equal and opposite on i and j; the pair loses -m_i m_j K |v_ij|^2.
                const T rhoj = load<T>(density, j);
                const T k = nu * (rhoi + rhoj) * (f * r2) / ((rhoi * rhoj) * (r2 + laminar_guard));
                const T kvx = k * dvx, kvy = k * dvy;
                laminar_x = mj * kvx;
                laminar_y = mj * kvy;
                subtract_from(ax, j, mi * kvx);
                subtract_from(ay, j, mi * kvy);
                if constexpr (kPairHeat) laminar_heat = mj * (kvx * dvx + kvy * dvy);
                if constexpr (kPairHeat && !kArtificial) sums.heat -= laminar_heat;
              }
              if constexpr (kArtificial) {
                // (S-20, S-21), Monaghan (1992): Pi_ij only for approaching pairs
                // (min(v.r, 0) makes mu, and so Pi, zero for receding ones).
                const T mu = h * min_of(v_dot_r, T(0.0)) / (r2 + eta2_h2);
                const T viscous =
                    (-alpha_c * mu + beta * mu * mu) / (0.5 * (rhoi + load<T>(density, j)));
                term += viscous;  // erratum 2: Pi_ij is added outside c^2/gamma
                if constexpr (kPairHeat && kLaminar) {
                  sums.heat += mj * viscous * v_dot_grad - laminar_heat;
                } else if constexpr (kPairHeat) {
                  sums.heat += mj * viscous * v_dot_grad;
                }
              }
              if constexpr (kContinuity && !kDiffusion) {
                sums.rate += mj * v_dot_grad;  // (S-3)
                add_to(density_rate, j, mi * v_dot_grad);
              }
              if constexpr (kDiffusion) {
                // s = C psi_ij . grad_i W_ij (ForcePairs::diffusion): Molteni &
                // Colagrossi (2009) with (r_j - r_i) . r_ij / r^2 = -1, less Antuono et
                // al.'s (2010) gradients or Fourtakas et al.'s (2019) hydrostatic part.
                T gx = gxi, gy = gyi;
                if constexpr (kGradient) {
                  gx += load<T>(gradient_x, j);
                  gy += load<T>(gradient_y, j);
                }
                T g_dot_r = gx * dx + gy * dy;
                if constexpr (kGradient) g_dot_r *= diffusion;
                const T s = f * ((ai - load<T>(diffusion_density, j)) - g_dot_r);
                const T to_i = s * load<T>(inverse_density, j);  // D_i's term / m_j
                const T to_j = s * inv_rhoi;                     // -D_j's term / m_i
                sums.rate += mj * (v_dot_grad + to_i);           // (S-3) + D_i
                add_to(density_rate, j, mi * (v_dot_grad - to_j));
              }
            }
            const T tgx = term * f * dx, tgy = term * f * dy;
            if constexpr (kLaminar) {
              sums.ax += laminar_x - mj * tgx;
              sums.ay += laminar_y - mj * tgy;
            } else {
              sums.ax -= mj * tgx;
              sums.ay -= mj * tgy;
            }
            add_to(ax, j, mi * tgx);
            add_to(ay, j, mi * tgy);
          };
          BlockSink sink(vector_sums);
          for_each_forward_segment(
              stencil, start, i, [&](std::uint32_t j0, std::uint32_t j1, double sx, double sy) {
                for_each_block(j0, j1, x, y, xi, yi, sx, sy, skip_r2, sink, body);
              });
          using Sums = PairSums<Vector>;
          ax[i] += sum_of(vector_sums, &Sums::ax) + scalar_sums.ax;
          ay[i] += sum_of(vector_sums, &Sums::ay) + scalar_sums.ay;
          if constexpr (kContinuity) {
            density_rate[i] += sum_of(vector_sums, &Sums::rate) + scalar_sums.rate;
          }
          // Each pair once: sum_i m_i sum_(j forward) m_j Pi_ij v_ij . g is the whole
          // (1/2) sum_i sum_j m_i m_j Pi_ij v_ij . grad_i W_ij (likewise the laminar term's).
          [[maybe_unused]] const double sum_heat =
              sum_of(vector_sums, &Sums::heat) + scalar_sums.heat;
          if constexpr (kPairHeat) heating[i] = mi * sum_heat;
        }
      });
}

/// ratio^n (ShiftPairs): by multiplication, ((ratio ratio) ratio) ..., for a whole n of
/// `whole` = 1 .. 8, else (whole = 0) std::pow lane by lane (the same libm call in either
/// instruction set's copy). Multiplication is the pair loop's cheap case (Sun et al.'s
/// n = 4); std::pow would be its most expensive term. kWhole > 0 is a whole n known when
/// compiling (the products unrolled, in the same order: the same bits); 0 reads `whole`.
template <int kWhole, class T>
[[gnu::always_inline]] inline T power_of(const T& ratio, int whole, double exponent) {
  const int n = kWhole > 0 ? kWhole : whole;
  if (n == 0) {
    if constexpr (std::is_same_v<T, double>) {
      return std::pow(ratio, exponent);
    } else {
      return T([&](auto lane) { return std::pow(static_cast<double>(ratio[lane]), exponent); });
    }
  }
  T result = ratio;
  for (int k = 1; k < n; ++k)
    result *= ratio;
  return result;
}

/// A particle's sums in the shift's pair loop (ShiftSums), one set per register of a block
/// and one for the scalar rest.
template <class T>
struct ShiftLanes {
  T gx = T(0.0), gy = T(0.0);                  // V [1 + R (W/W_ref)^n] grad W
  T bxx = T(0.0), bxy = T(0.0), byy = T(0.0);  // -V (r_i - r_j) (x) grad W (symmetric)
  T uxx = T(0.0), uxy = T(0.0), uyx = T(0.0), uyy = T(0.0);  // V (v_j - v_i) (x) grad W
  T summation = T(0.0);                                      // m f(q) (ShiftPairs::summation)
  auto tie() { return std::tie(gx, gy, bxx, bxy, byy, uxx, uxy, uyx, uyy, summation); }
};

/// The shift sweep's SumShape when it sums no density (ShiftPairs::summation null).
struct NoSummation {};

/// Particle shifting's pair loop (ShiftPairs; the method in shifting.hpp), each pair once:
/// for i < j in the forward stencil, with g = grad_i W_ij = F (r_i - r_j), d = r_i - r_j,
/// V = m / rho and grad_j W_ji = -g,
///   c_i += V_j [1 + R (f_ij / f_ref,i)^n] g,  c_j -= V_i [1 + R (f_ij / f_ref,j)^n] g
///                                             (Sun et al. 2017 eq. 7),
///   B_i -= V_j d (x) g,  B_j -= V_i d (x) g   ((r_j - r_i) (x) g and (r_i - r_j) (x) -g),
///   U_i += V_j (v_j - v_i) (x) g,  U_j += V_i (v_j - v_i) (x) g
///                                             (Lind et al. 2012, Randles & Libersky 1996),
/// where W_ij / W(dx) = f(q_ij) / f(dx / h) (sigma / h^2 cancels). B is symmetric
/// (d (x) g = F d (x) d): its xy stands for yx too.
/// kWhole: the anti-clumping exponent where the entry point knows it whole (power_of), else 0.
/// SumShape: the shape of ShiftPairs::summation's kernel, or NoSummation.
template <class Shape, bool kCorrect, int kWhole, class SumShape>
void shift_impl(const ShiftPairs& in) {
  constexpr bool kSum = !std::is_same_v<SumShape, NoSummation>;
  const double h = in.smoothing_length;
  const double inv_h = 1.0 / h;
  // grad_i W_ij = F(r) (r_i - r_j), F = sigma/h^3 f'(q) / r (METHOD.md "Kernel").
  const double gradient_norm = Shape::kSigma / (h * h * h);
  const double skip_r2 = 4.0 * h * h * (1.0 + 1e-12);  // for_each_block()
  const double anti_clumping = in.anti_clumping, exponent = in.anti_clumping_exponent;
  // (The range test comes first: a huge exponent must not be converted to int.)
  const bool by_multiplication =
      exponent >= 1.0 && exponent <= 8.0 && exponent == std::floor(exponent);
  const int whole = by_multiplication ? static_cast<int>(exponent) : 0;
  const double *x = in.x, *y = in.y, *vx = in.vx, *vy = in.vy;
  const double *volumes = in.volume, *inverse_reference = in.inverse_reference;
  double* __restrict gradient_x = in.sums.gradient_x;
  double* __restrict gradient_y = in.sums.gradient_y;
  double* __restrict moment_xx = in.sums.moment_xx;
  double* __restrict moment_xy = in.sums.moment_xy;
  double* __restrict moment_yy = in.sums.moment_yy;
  double* __restrict velocity_xx = in.sums.velocity_xx;
  double* __restrict velocity_xy = in.sums.velocity_xy;
  double* __restrict velocity_yx = in.sums.velocity_yx;
  double* __restrict velocity_yy = in.sums.velocity_yy;
  const double* mass = in.mass;
  double* __restrict summation = in.summation;
  const std::uint32_t* start = in.grid->cell_start().data();
  for_each_cell_forward(
      *in.grid,
      in.threads, [=](std::uint32_t cell, const Stencil& stencil) __attribute__((always_inline)) {
        for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
          const double xi = x[i], yi = y[i], volume_i = volumes[i];
          const double inverse_reference_i = inverse_reference[i];
          [[maybe_unused]] const double mi = kSum ? mass[i] : 0.0;
          [[maybe_unused]] const double vxi = kCorrect ? vx[i] : 0.0;
          [[maybe_unused]] const double vyi = kCorrect ? vy[i] : 0.0;
          std::array<ShiftLanes<Vector>, kParts> vector_sums{};
          ShiftLanes<double> scalar_sums;
          const auto body = [&](auto j, auto part, auto dx, auto dy, auto r2)
              __attribute__((always_inline)) {
            using T = decltype(r2);
            auto& lanes = part_of(part, vector_sums, scalar_sums);
            const T r = sqrt_of(r2);
            const T q = r * inv_h;
            const T f = Shape::gradient_factor(r, q, gradient_norm, inv_h);
            const T gwx = f * dx, gwy = f * dy;  // (dx, dy) = r_i - r_j
            const T w = Shape::value(q);
            const T volume_j = load<T>(volumes, j);
            const T weight_i =
                volume_j *
                (1.0 + anti_clumping * power_of<kWhole>(w * inverse_reference_i, whole, exponent));
            const T weight_j =
                volume_i *
                (1.0 + anti_clumping *
                           power_of<kWhole>(w * load<T>(inverse_reference, j), whole, exponent));
            lanes.gx += weight_i * gwx;
            lanes.gy += weight_i * gwy;
            subtract_from(gradient_x, j, weight_j * gwx);
            subtract_from(gradient_y, j, weight_j * gwy);
            if constexpr (kCorrect) {
              lanes.bxx -= volume_j * dx * gwx;
              lanes.bxy -= volume_j * dx * gwy;
              lanes.byy -= volume_j * dy * gwy;
              subtract_from(moment_xx, j, volume_i * dx * gwx);
              subtract_from(moment_xy, j, volume_i * dx * gwy);
              subtract_from(moment_yy, j, volume_i * dy * gwy);
              const T dvx = load<T>(vx, j) - vxi, dvy = load<T>(vy, j) - vyi;
              lanes.uxx += volume_j * dvx * gwx;
              lanes.uxy += volume_j * dvx * gwy;
              lanes.uyx += volume_j * dvy * gwx;
              lanes.uyy += volume_j * dvy * gwy;
              add_to(velocity_xx, j, volume_i * dvx * gwx);
              add_to(velocity_xy, j, volume_i * dvx * gwy);
              add_to(velocity_yx, j, volume_i * dvy * gwx);
              add_to(velocity_yy, j, volume_i * dvy * gwy);
            }
            if constexpr (kSum) {
              // density_impl's terms (uniform false), q as there: sqrt(r2) / h.
              const T ws = SumShape::value(q);
              lanes.summation += load<T>(mass, j) * ws;
              add_to(summation, j, mi * ws);
            }
          };
          BlockSink sink(vector_sums);
          for_each_forward_segment(
              stencil, start, i, [&](std::uint32_t j0, std::uint32_t j1, double sx, double sy) {
                for_each_block<false>(j0, j1, x, y, xi, yi, sx, sy, skip_r2, sink, body);
              });
          using Lanes = ShiftLanes<Vector>;
          gradient_x[i] += sum_of(vector_sums, &Lanes::gx) + scalar_sums.gx;
          gradient_y[i] += sum_of(vector_sums, &Lanes::gy) + scalar_sums.gy;
          if constexpr (kCorrect) {
            moment_xx[i] += sum_of(vector_sums, &Lanes::bxx) + scalar_sums.bxx;
            moment_xy[i] += sum_of(vector_sums, &Lanes::bxy) + scalar_sums.bxy;
            moment_yy[i] += sum_of(vector_sums, &Lanes::byy) + scalar_sums.byy;
            velocity_xx[i] += sum_of(vector_sums, &Lanes::uxx) + scalar_sums.uxx;
            velocity_xy[i] += sum_of(vector_sums, &Lanes::uxy) + scalar_sums.uxy;
            velocity_yx[i] += sum_of(vector_sums, &Lanes::uyx) + scalar_sums.uyx;
            velocity_yy[i] += sum_of(vector_sums, &Lanes::uyy) + scalar_sums.uyy;
          }
          if constexpr (kSum) {
            summation[i] += sum_of(vector_sums, &Lanes::summation) + scalar_sums.summation;
          }
        }
      });
}

/// A particle's sums in the gradient's pair loop (GradientPairs), one set per register of a
/// block and one for the scalar rest.
template <class T>
struct GradientLanes {
  T bxx = T(0.0), bxy = T(0.0), byy = T(0.0);  // -V (r_i - r_j) (x) grad W (symmetric)
  T gx = T(0.0), gy = T(0.0);                  // V (f_j - f_i) grad W
  T summation = T(0.0);                        // m f(q) (GradientPairs::summation)
  auto tie() { return std::tie(bxx, bxy, byy, gx, gy, summation); }
};

/// Antuono et al.'s (2010) gradient sums (GradientPairs), each pair once: for i < j in the
/// forward stencil, with g = grad_i W_ij = F (r_i - r_j), d = r_i - r_j, V = m / rho,
///   B_i -= V_j d (x) g,  B_j -= V_i d (x) g,  G_i += V_j (f_j - f_i) g,  G_j += V_i (f_j - f_i) g,
/// each term written as shift_impl writes B and U's first row (the same bits); with kSum
/// also GradientPairs::summation, density_impl's terms.
template <class Shape, bool kSum>
void gradient_impl(const GradientPairs& in) {
  const double h = in.smoothing_length;
  const double inv_h = 1.0 / h;
  // grad_i W_ij = F(r) (r_i - r_j), F = sigma/h^3 f'(q) / r (METHOD.md "Kernel").
  const double gradient_norm = Shape::kSigma / (h * h * h);
  const double skip_r2 = 4.0 * h * h * (1.0 + 1e-12);  // for_each_block()
  const double *x = in.x, *y = in.y, *field = in.field, *volumes = in.volume;
  double* __restrict moment_xx = in.moment_xx;
  double* __restrict moment_xy = in.moment_xy;
  double* __restrict moment_yy = in.moment_yy;
  double* __restrict gradient_x = in.gradient_x;
  double* __restrict gradient_y = in.gradient_y;
  const double* mass = in.mass;
  double* __restrict summation = in.summation;
  const std::uint32_t* start = in.grid->cell_start().data();
  for_each_cell_forward(
      *in.grid,
      in.threads, [=](std::uint32_t cell, const Stencil& stencil) __attribute__((always_inline)) {
        for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
          const double xi = x[i], yi = y[i], volume_i = volumes[i], fi = field[i];
          [[maybe_unused]] const double mi = kSum ? mass[i] : 0.0;
          std::array<GradientLanes<Vector>, kParts> vector_sums{};
          GradientLanes<double> scalar_sums;
          const auto body = [&](auto j, auto part, auto dx, auto dy, auto r2)
              __attribute__((always_inline)) {
            using T = decltype(r2);
            auto& lanes = part_of(part, vector_sums, scalar_sums);
            const T r = sqrt_of(r2);
            const T f = Shape::gradient_factor(r, r * inv_h, gradient_norm, inv_h);
            const T gwx = f * dx, gwy = f * dy;  // (dx, dy) = r_i - r_j
            const T volume_j = load<T>(volumes, j);
            lanes.bxx -= volume_j * dx * gwx;
            lanes.bxy -= volume_j * dx * gwy;
            lanes.byy -= volume_j * dy * gwy;
            subtract_from(moment_xx, j, volume_i * dx * gwx);
            subtract_from(moment_xy, j, volume_i * dx * gwy);
            subtract_from(moment_yy, j, volume_i * dy * gwy);
            const T df = load<T>(field, j) - fi;
            lanes.gx += volume_j * df * gwx;
            lanes.gy += volume_j * df * gwy;
            add_to(gradient_x, j, volume_i * df * gwx);
            add_to(gradient_y, j, volume_i * df * gwy);
            if constexpr (kSum) {
              // density_impl's terms (uniform false), q as there: sqrt(r2) / h.
              const T w = Shape::value(r * inv_h);
              lanes.summation += load<T>(mass, j) * w;
              add_to(summation, j, mi * w);
            }
          };
          BlockSink sink(vector_sums);
          for_each_forward_segment(
              stencil, start, i, [&](std::uint32_t j0, std::uint32_t j1, double sx, double sy) {
                for_each_block<false>(j0, j1, x, y, xi, yi, sx, sy, skip_r2, sink, body);
              });
          using Lanes = GradientLanes<Vector>;
          moment_xx[i] += sum_of(vector_sums, &Lanes::bxx) + scalar_sums.bxx;
          moment_xy[i] += sum_of(vector_sums, &Lanes::bxy) + scalar_sums.bxy;
          moment_yy[i] += sum_of(vector_sums, &Lanes::byy) + scalar_sums.byy;
          gradient_x[i] += sum_of(vector_sums, &Lanes::gx) + scalar_sums.gx;
          gradient_y[i] += sum_of(vector_sums, &Lanes::gy) + scalar_sums.gy;
          if constexpr (kSum) {
            summation[i] += sum_of(vector_sums, &Lanes::summation) + scalar_sums.summation;
          }
        }
      });
}

/// f(std::integral_constant<bool, flag>) for the run-time `flag`.
template <class F>
void with_flag(bool flag, F&& f) {
  if (flag) {
    f(std::true_type{});
  } else {
    f(std::false_type{});
  }
}

/// f(std::integral_constant<Viscosity, v>) for the run-time `v`.
template <class F>
void with_viscosity(Viscosity v, F&& f) {
  using C = std::integral_constant<Viscosity, Viscosity::none>;
  switch (v) {
    case Viscosity::artificial:
      return f(std::integral_constant<Viscosity, Viscosity::artificial>{});
    case Viscosity::laminar:
      return f(std::integral_constant<Viscosity, Viscosity::laminar>{});
    case Viscosity::both:
      return f(std::integral_constant<Viscosity, Viscosity::both>{});
    case Viscosity::none:
      break;
  }
  f(C{});
}

}  // namespace

void density_pairs(const DensityPairs& in) {
  with_shape(in.kernel, [&](auto shape) {
    with_flag(in.uniform,
              [&](auto uniform) { density_impl<decltype(shape), decltype(uniform)::value>(in); });
  });
}

void force_pairs(const ForcePairs& in) {
  // The variants: no continuity, continuity, continuity with diffusion (without or with
  // Antuono's gradients).
  const bool gradient = in.density_gradient_x != nullptr && in.density_gradient_y != nullptr;
  const int density_terms = in.continuity ? (in.diffusion != 0.0 ? (gradient ? 3 : 2) : 1) : 0;
  with_shape(in.kernel, [&](auto shape) {
    with_viscosity(in.viscosity, [&](auto viscous) {
      with_flag(in.uniform, [&](auto uniform) {
        constexpr Viscosity kViscous = decltype(viscous)::value;
        constexpr bool kUniform = decltype(uniform)::value;
        using Shape = decltype(shape);
        if (density_terms == 3) return force_impl<Shape, kViscous, true, true, true, kUniform>(in);
        if (density_terms == 2) return force_impl<Shape, kViscous, true, true, false, kUniform>(in);
        if (density_terms == 1)
          return force_impl<Shape, kViscous, true, false, false, kUniform>(in);
        force_impl<Shape, kViscous, false, false, false, kUniform>(in);
      });
    });
  });
}

void shift_pairs(const ShiftPairs& in) {
  // Sun et al.'s n = 4 (the scenes') with its products unrolled; any other n as read.
  const bool fourth = in.anti_clumping_exponent == 4.0;
  with_shape(in.kernel, [&](auto shape) {
    with_flag(in.correct_velocity, [&](auto correct) {
      using Shape = decltype(shape);
      constexpr bool kCorrect = decltype(correct)::value;
      auto run = [&](auto sum_shape) {
        using SumShape = decltype(sum_shape);
        if (fourth) return shift_impl<Shape, kCorrect, 4, SumShape>(in);
        shift_impl<Shape, kCorrect, 0, SumShape>(in);
      };
      if (in.summation == nullptr) return run(NoSummation{});
      with_shape(in.summation_kernel, run);
    });
  });
}

void gradient_pairs(const GradientPairs& in) {
  with_shape(in.kernel, [&](auto shape) {
    with_flag(in.summation != nullptr,
              [&](auto sum) { gradient_impl<decltype(shape), decltype(sum)::value>(in); });
  });
}

}  // namespace sph::sweeps::SPH_SWEEP_ISA

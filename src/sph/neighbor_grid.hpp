#pragma once
/// \file neighbor_grid.hpp
/// O(N) neighbour search on a box periodic or closed per axis (METHOD.md "Periodic
/// boundaries"): a uniform cell grid whose cells wrap around along a periodic axis and stop
/// at the edge along a closed one. Cells are at least support_radius / subdivision wide,
/// so every neighbour within the support lies in the (2s+1) x (2s+1) cells around a
/// particle's cell (s = subdivision). Built by a stable counting sort, so the order of
/// particles within a cell, and hence every pair sum, is the same for any thread count.
///
/// A stencil is a list of row segments, computed on demand: runs of cells that are
/// consecutive in memory and share one periodic shift. With the particles in cell order, a
/// segment is one contiguous index range, and the minimum image of a pair inside it is a
/// plain subtraction of the segment's shift: no per-pair branch.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "config.hpp"

namespace sph {

/// The largest grid subdivision (cells of support_radius / s, a (2s+1)^2 stencil).
inline constexpr int kMaxSubdivision = 4;

/// The most cells a grid may have (a cell count computed from input, checked before any
/// allocation: each cell costs a few words, and cell indices are 32-bit).
inline constexpr std::int64_t kMaxGridCells = std::int64_t{1} << 28;

/// `v` wrapped into [0, length) along a periodic axis of length `length`: v - length
/// floor(v / length) where v lies outside (a v inside is returned as it is), and 0 where that
/// rounds a tiny negative v up to exactly `length`. The one periodic wrap of the code: the
/// fluid at every evaluation, wall particles and wall points, jittered lattice sites.
inline double wrap_periodic(double v, double length) {
  if (v < 0.0 || v >= length) v -= length * std::floor(v / length);
  return v >= length ? 0.0 : v;
}

/// Minimum-image separation along one periodic axis of length `length`
/// (|d| < length on entry, |result| <= length / 2). Exactly antisymmetric in floating
/// point: min_image(-d) == -min_image(d).
inline double min_image(double d, double length, double half_length) {
  if (d > half_length) return d - length;
  if (d < -half_length) return d + length;
  return d;
}

/// A run of consecutive cells [first_cell, last_cell] around a cell, whose particles are
/// seen shifted by (shift_x, shift_y): the separation is (x_i - x_j) - shift_x.
struct StencilSegment {
  std::uint32_t first_cell;
  std::uint32_t last_cell;
  double shift_x;
  double shift_y;
};

/// The segments of one cell's stencil, computed on demand (no per-cell storage): at most
/// two per stencil row (a row splits where it wraps around a periodic x).
class Stencil {
 public:
  static constexpr int kMaxSegments = 2 * (2 * kMaxSubdivision + 1);
  const StencilSegment* begin() const { return segment_.data(); }
  const StencilSegment* end() const { return segment_.data() + count_; }
  int size() const { return count_; }
  void add(const StencilSegment& s) { segment_[static_cast<std::size_t>(count_++)] = s; }
  /// Moves every segment one cell along x: the stencil of the next cell of a row, where
  /// NeighborGrid::stencil_advances says it is.
  void advance() {
    for (int k = 0; k < count_; ++k) {
      ++segment_[static_cast<std::size_t>(k)].first_cell;
      ++segment_[static_cast<std::size_t>(k)].last_cell;
    }
  }

 private:
  std::array<StencilSegment, static_cast<std::size_t>(kMaxSegments)> segment_{};
  int count_ = 0;
};

class NeighborGrid {
 public:
  /// Grid of floor(width / (support_radius / subdivision)) cells along x (at least one),
  /// likewise y. Throws std::invalid_argument when a periodic axis has fewer than 3
  /// support-radius cells (the box must be at least 3 support radii wide there: METHOD.md
  /// "Periodic boundaries"), or when the grid would have more than kMaxGridCells cells (a
  /// smoothing length tiny against the box). Two grids built with the same arguments have
  /// the same cells and stencils, so a stencil of one indexes the other (forces.cpp's wall sweep).
  NeighborGrid(const Domain& domain, double support_radius, int subdivision = 2);

  /// Sorts particle indices [0, n) by cell. Positions must lie in the box (a position just
  /// outside a closed edge is counted in the edge cell). `threads` (OpenMP threads, 0 = the
  /// OpenMP default) share the cell lookups; the order is the same for any number.
  void build(const double* x, const double* y, std::size_t n, int threads = 1);

  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }
  /// At most kMaxGridCells, so it fits an int.
  int cell_count() const { return cells_x_ * cells_y_; }
  int cell_of(double x, double y) const;

  /// Particle indices sorted by cell; cell c holds sorted()[cell_start()[c] ..
  /// cell_start()[c+1]).
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }
  const std::vector<std::uint32_t>& cell_start() const { return cell_start_; }
  /// The cell of each particle index, from the last build.
  const std::vector<std::uint32_t>& particle_cell() const { return particle_cell_; }

  /// The stencil of `cell`: segments covering each of the (2s+1)^2 surrounding cells
  /// exactly once.
  Stencil stencil(std::uint32_t cell) const;

  /// The forward half of the stencil, for sweeps that visit each pair once (Newton's third
  /// law): the cell itself and the s cells after it in its row, then the 2s+1 cells of
  /// each of the s rows above. Every pair of cells within the stencil's reach is in
  /// exactly one of the two cells' forward stencils, or is the cell itself. The first
  /// segment always begins with `cell` itself (shift 0): a pair loop starts it at the
  /// particle after i, so that pairs inside the cell are visited once too.
  Stencil forward_stencil(std::uint32_t cell) const;

  /// True when the stencil (and the forward stencil) of the cell in column cx is that of
  /// column cx - 1 of the same row advanced by one cell (Stencil::advance): neither reaches
  /// an x edge, where a segment wraps or is clipped. Lets a sweep along a row skip most
  /// stencil computations.
  bool stencil_advances(int cx) const {
    return cx - 1 - subdivision_ >= 0 && cx + subdivision_ <= cells_x_ - 1;
  }

  /// Rows of cells grouped so that the forward stencils of different rows in one group
  /// reach disjoint rows (rows cy .. cy+s, wrapped along a periodic y): rows of one group
  /// may be swept at once by different threads, each writing its own and its forward
  /// neighbours' entries. The groups and their order depend only on the grid, never on the
  /// number of threads.
  const std::vector<std::vector<int>>& row_groups() const { return row_groups_; }

  /// Calls f(j, shift_x, shift_y) for every particle j in the stencil of `cell`
  /// (positions in build order, i.e. indices into the arrays given to build()).
  template <class F>
  void for_each_candidate(std::uint32_t cell, F&& f) const {
    for (const StencilSegment& s : stencil(cell)) {
      const std::uint32_t end = cell_start_[s.last_cell + 1];
      for (std::uint32_t k = cell_start_[s.first_cell]; k < end; ++k) {
        f(sorted_[k], s.shift_x, s.shift_y);
      }
    }
  }

 private:
  int cells_x_ = 0;
  int cells_y_ = 0;
  double inv_cell_w_ = 0.0;
  double inv_cell_h_ = 0.0;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> sorted_;
  std::vector<std::uint32_t> particle_cell_;
  std::vector<std::uint32_t> fill_;
  /// Adds the cells [cx + from, cx + to] of row ny (already wrapped) with shift_y,
  /// split where they wrap along a periodic x, clipped along a closed one.
  void add_row(Stencil& st, int cx, int from, int to, int ny, double shift_y) const;
  /// Row cy + dy wrapped along a periodic y (with its shift), or -1 beyond a closed edge.
  int wrap_row(int cy, int dy, double& shift_y) const;

  int subdivision_ = 2;
  Domain domain_;
  std::vector<std::vector<int>> row_groups_;
};

}  // namespace sph

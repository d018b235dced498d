#include "neighbor_grid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "parallel.hpp"

namespace sph {

NeighborGrid::NeighborGrid(const Domain& domain, double support_radius, int subdivision) {
  if (!(support_radius > 0.0)) throw std::invalid_argument("support radius must be positive");
  if (subdivision < 1) throw std::invalid_argument("grid subdivision must be >= 1");
  if (!(domain.width > 0.0) || !(domain.height > 0.0)) {
    throw std::invalid_argument("domain size must be positive");
  }
  // Only a periodic axis needs 3 support radii: there a narrower box would let the stencil
  // meet the same cell from both sides. A closed axis has no wrap and needs one cell.
  if ((domain.periodic_x && std::floor(domain.width / support_radius) < 3) ||
      (domain.periodic_y && std::floor(domain.height / support_radius) < 3)) {
    throw std::invalid_argument(
        "box " + std::to_string(domain.width) + " x " + std::to_string(domain.height) +
        " is narrower than 3 support radii (2h = " + std::to_string(support_radius) +
        ") on a periodic axis");
  }
  if (subdivision > kMaxSubdivision) throw std::invalid_argument("grid subdivision too large");
  const double cell_min = support_radius / subdivision;
  // Counted in double (exact up to 2^53, and no overflow for any finite ratio) and checked
  // before anything is converted or allocated.
  const double along_x = std::max(1.0, std::floor(domain.width / cell_min));
  const double along_y = std::max(1.0, std::floor(domain.height / cell_min));
  if (!(along_x * along_y <= static_cast<double>(kMaxGridCells))) {
    std::ostringstream what;
    what.precision(6);
    what << "smoothing_length " << support_radius / 2.0 << " gives " << along_x << " x " << along_y
         << " neighbour cells (of size 2h / " << subdivision << ") in the " << domain.width << " x "
         << domain.height << " box, more than " << kMaxGridCells;
    throw std::invalid_argument(what.str());
  }
  cells_x_ = static_cast<int>(along_x);
  cells_y_ = static_cast<int>(along_y);
  inv_cell_w_ = cells_x_ / domain.width;
  inv_cell_h_ = cells_y_ / domain.height;
  cell_start_.assign(static_cast<std::size_t>(cell_count()) + 1, 0);
  subdivision_ = subdivision;
  domain_ = domain;

  // Row groups for forward sweeps: row cy writes rows cy .. cy+s, so two rows of a group
  // must be more than s rows apart (cyclically along a periodic y). Rows cy mod (s+1)
  // form s+1 groups over the first multiple of s+1 rows; along a periodic y the remaining
  // rows (fewer than s+1, each within s of row 0 cyclically) get a group each.
  const int groups = subdivision + 1;
  const int regular = domain.periodic_y ? cells_y_ - cells_y_ % groups : cells_y_;
  row_groups_.assign(static_cast<std::size_t>(std::min(groups, cells_y_)), {});
  for (int cy = 0; cy < regular; ++cy)
    row_groups_[static_cast<std::size_t>(cy % groups)].push_back(cy);
  for (int cy = regular; cy < cells_y_; ++cy)
    row_groups_.push_back({cy});
}

int NeighborGrid::wrap_row(int cy, int dy, double& shift_y) const {
  // With >= 2s+1 cells per periodic axis (guaranteed: >= 3 support radii = 3s cells), no
  // cell appears twice in a stencil.
  int ny = cy + dy;
  shift_y = 0.0;
  if (ny >= 0 && ny < cells_y_) return ny;
  if (!domain_.periodic_y) return -1;  // no cells beyond a closed edge
  if (ny < 0) {
    shift_y = -domain_.height;  // y_j seen at y_j - height
    return ny + cells_y_;
  }
  shift_y = domain_.height;
  return ny - cells_y_;
}

void NeighborGrid::add_row(Stencil& st, int cx, int from, int to, int ny, double shift_y) const {
  auto add = [&](int first, int last, double shift_x) {
    st.add({static_cast<std::uint32_t>(ny * cells_x_ + first),
            static_cast<std::uint32_t>(ny * cells_x_ + last), shift_x, shift_y});
  };
  const int lo = cx + from, hi = cx + to;
  if (!domain_.periodic_x) {
    const int first = std::max(lo, 0), last = std::min(hi, cells_x_ - 1);
    if (first <= last) add(first, last, 0.0);
  } else if (lo < 0) {
    add(lo + cells_x_, cells_x_ - 1, -domain_.width);
    add(0, hi, 0.0);
  } else if (hi >= cells_x_) {
    add(lo, cells_x_ - 1, 0.0);
    add(0, hi - cells_x_, domain_.width);
  } else {
    add(lo, hi, 0.0);
  }
}

Stencil NeighborGrid::stencil(std::uint32_t cell) const {
  const int cx = static_cast<int>(cell) % cells_x_, cy = static_cast<int>(cell) / cells_x_;
  const int s = subdivision_;
  Stencil st;
  for (int dy = -s; dy <= s; ++dy) {
    double shift_y = 0.0;
    const int ny = wrap_row(cy, dy, shift_y);
    if (ny >= 0) add_row(st, cx, -s, s, ny, shift_y);
  }
  return st;
}

Stencil NeighborGrid::forward_stencil(std::uint32_t cell) const {
  const int cx = static_cast<int>(cell) % cells_x_, cy = static_cast<int>(cell) / cells_x_;
  const int s = subdivision_;
  Stencil st;
  add_row(st, cx, 0, s, cy, 0.0);  // starts with the cell itself: lo = cx >= 0
  for (int dy = 1; dy <= s; ++dy) {
    double shift_y = 0.0;
    const int ny = wrap_row(cy, dy, shift_y);
    if (ny >= 0) add_row(st, cx, -s, s, ny, shift_y);
  }
  return st;
}

int NeighborGrid::cell_of(double x, double y) const {
  // Clamp guards positions that round onto the far edge (x == width after a wrap, a wall
  // particle on the edge of a closed axis).
  // Clamped before the conversion, so that a position far outside cannot overflow the int;
  // a NaN (a diverged particle) fails the first comparison and goes to cell 0. Comparisons,
  // not std::fmin/fmax: GCC calls libm for those (3 % of a continuity run's step).
  auto clamp = [](double v, double top) {
    const double low = v >= 0.0 ? v : 0.0;  // NaN: 0
    return low <= top ? low : top;
  };
  const int cx = static_cast<int>(clamp(x * inv_cell_w_, cells_x_ - 1.0));
  const int cy = static_cast<int>(clamp(y * inv_cell_h_, cells_y_ - 1.0));
  return cy * cells_x_ + cx;
}

void NeighborGrid::build(const double* x, const double* y, std::size_t n, int threads) {
  particle_cell_.resize(n);
  sorted_.resize(n);
  std::uint32_t* cell = particle_cell_.data();
  const auto count = static_cast<std::int64_t>(n);
  parallel_for(count, thread_count(threads), kIndexChunk,
               [&](std::int64_t i) { cell[i] = static_cast<std::uint32_t>(cell_of(x[i], y[i])); });
  // The counting sort itself is serial: its order is the particles' index order.
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i)
    ++cell_start_[cell[i] + 1];
  for (std::size_t c = 1; c < cell_start_.size(); ++c)
    cell_start_[c] += cell_start_[c - 1];
  // Stable scatter: within a cell, particles keep their index order.
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    sorted_[fill_[particle_cell_[i]]++] = static_cast<std::uint32_t>(i);
  }
}

}  // namespace sph

// The cell grid finds exactly the pairs a brute-force minimum-image search finds.
#include "sph/neighbor_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace sph {
namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet brute_force(const std::vector<double>& x, const std::vector<double>& y, const Domain& d,
                    double radius) {
  PairSet pairs;
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    for (std::uint32_t j = 0; j < x.size(); ++j) {
      double dx = std::remainder(x[i] - x[j], d.width);  // independent minimum image
      double dy = std::remainder(y[i] - y[j], d.height);
      if (dx * dx + dy * dy < radius * radius) pairs.insert({i, j});
    }
  }
  return pairs;
}

PairSet from_grid(const std::vector<double>& x, const std::vector<double>& y, const Domain& d,
                  double radius, int subdivision) {
  NeighborGrid grid(d, radius, subdivision);
  grid.build(x.data(), y.data(), x.size());
  PairSet pairs;
  for (std::uint32_t i = 0; i < x.size(); ++i) {
    grid.for_each_candidate(grid.particle_cell()[i], [&](std::uint32_t j, double sx, double sy) {
      // The segment's shift must be the minimum image for every pair inside the support.
      const double dx = (x[i] - x[j]) - sx;
      const double dy = (y[i] - y[j]) - sy;
      if (dx * dx + dy * dy < radius * radius) {
        EXPECT_EQ(dx, min_image(x[i] - x[j], d.width, 0.5 * d.width));
        EXPECT_EQ(dy, min_image(y[i] - y[j], d.height, 0.5 * d.height));
      }
      if (dx * dx + dy * dy < radius * radius) {
        // Each candidate must be visited once: a duplicate would double a pair's weight.
        EXPECT_TRUE(pairs.insert({i, j}).second) << "pair visited twice: " << i << "," << j;
      }
    });
  }
  return pairs;
}

// Seeded random points in several box shapes, including boxes of exactly 3 cells and
// cells that do not divide the box evenly; points on the edges included.
TEST(NeighborGrid, MatchesBruteForceWithPeriodicWrap) {
  std::mt19937_64 random(12345);
  struct Case {
    double width, height, radius;
    int points;
  };
  for (const Case c :
       {Case{1.0, 1.0, 0.1, 400}, Case{2.0, 0.5, 0.16, 300}, Case{0.31, 3.0, 0.1, 300},
        Case{1.0, 1.0, 0.33, 200}, Case{5.0, 1.0, 0.07, 500}}) {
    Domain d;
    d.width = c.width;
    d.height = c.height;
    std::uniform_real_distribution<double> ux(0.0, c.width), uy(0.0, c.height);
    std::vector<double> x(c.points), y(c.points);
    for (int k = 0; k < c.points; ++k) {
      x[k] = ux(random);
      y[k] = uy(random);
    }
    x[0] = 0.0;  // on the edges, where wrap-around matters most
    y[0] = 0.0;
    x[1] = std::nextafter(c.width, 0.0);
    y[1] = std::nextafter(c.height, 0.0);
    const PairSet expected = brute_force(x, y, d, c.radius);
    for (const int subdivision : {1, 2, 3}) {
      const PairSet found = from_grid(x, y, d, c.radius, subdivision);
      EXPECT_EQ(found, expected) << c.width << " x " << c.height << ", r = " << c.radius
                                 << ", subdivision " << subdivision;
    }
    EXPECT_GT(expected.size(), x.size());  // the case has real neighbours
  }
}

// The forward half stencil (NeighborGrid::forward_stencil, for the pair-once sweeps) visits
// every unordered pair within the radius exactly once, with the minimum-image shift, on
// periodic and closed boxes; and rows of one row group never write the same row.
TEST(NeighborGrid, ForwardStencilVisitsEachPairOnceAndRowGroupsAreDisjoint) {
  std::mt19937_64 random(777);
  struct Case {
    double width, height, radius;
    bool periodic_x, periodic_y;
  };
  for (const Case c : {Case{1.0, 1.0, 0.1, true, true}, Case{2.0, 0.5, 0.16, true, true},
                       Case{0.31, 3.0, 0.1, true, true}, Case{1.0, 0.7, 0.1, true, false},
                       Case{1.0, 1.0, 0.12, false, false}, Case{0.7, 1.0, 0.1, false, true}}) {
    Domain d;
    d.width = c.width;
    d.height = c.height;
    d.periodic_x = c.periodic_x;
    d.periodic_y = c.periodic_y;
    std::uniform_real_distribution<double> ux(0.0, c.width), uy(0.0, c.height);
    std::vector<double> x(300), y(300);
    for (std::size_t k = 0; k < x.size(); ++k) {
      x[k] = ux(random);
      y[k] = uy(random);
    }
    auto separation = [&](double d_, double length, bool periodic) {
      return periodic ? std::remainder(d_, length) : d_;
    };
    for (const int subdivision : {1, 2, 3}) {
      NeighborGrid grid(d, c.radius, subdivision);
      grid.build(x.data(), y.data(), x.size());
      // Positions in cell order, as the sweeps see them.
      std::vector<double> xs, ys;
      for (const std::uint32_t k : grid.sorted()) {
        xs.push_back(x[k]);
        ys.push_back(y[k]);
      }
      PairSet expected, found;
      for (std::uint32_t i = 0; i < xs.size(); ++i) {
        for (std::uint32_t j = i + 1; j < xs.size(); ++j) {
          const double dx = separation(xs[i] - xs[j], d.width, d.periodic_x);
          const double dy = separation(ys[i] - ys[j], d.height, d.periodic_y);
          if (dx * dx + dy * dy < c.radius * c.radius) expected.insert({i, j});
        }
      }
      const auto& start = grid.cell_start();
      for (std::uint32_t cell = 0; cell < static_cast<std::uint32_t>(grid.cell_count()); ++cell) {
        const Stencil st = grid.forward_stencil(cell);
        ASSERT_GT(st.size(), 0);
        EXPECT_EQ(st.begin()->first_cell, cell);  // the cell itself comes first, unshifted
        EXPECT_EQ(st.begin()->shift_x, 0.0);
        EXPECT_EQ(st.begin()->shift_y, 0.0);
        for (std::uint32_t i = start[cell]; i < start[cell + 1]; ++i) {
          bool first = true;
          for (const StencilSegment& s : st) {
            const std::uint32_t j0 = first ? i + 1 : start[s.first_cell];
            first = false;
            for (std::uint32_t j = j0; j < start[s.last_cell + 1]; ++j) {
              const double dx = (xs[i] - xs[j]) - s.shift_x, dy = (ys[i] - ys[j]) - s.shift_y;
              if (dx * dx + dy * dy >= c.radius * c.radius) continue;
              EXPECT_DOUBLE_EQ(dx, separation(xs[i] - xs[j], d.width, d.periodic_x));
              const auto pair = std::make_pair(std::min(i, j), std::max(i, j));
              EXPECT_TRUE(found.insert(pair).second) << "pair visited twice: " << i << "," << j;
            }
          }
        }
      }
      EXPECT_EQ(found, expected) << c.width << " x " << c.height << ", subdivision " << subdivision;
      EXPECT_GT(expected.size(), 0u);

      // Row groups: every row once, and no two rows of a group write a common row.
      std::vector<int> seen(static_cast<std::size_t>(grid.cells_y()), 0);
      for (const std::vector<int>& rows : grid.row_groups()) {
        std::set<int> written;
        for (const int cy : rows) {
          ++seen[static_cast<std::size_t>(cy)];
          for (int dy = 0; dy <= subdivision; ++dy) {
            int ny = cy + dy;
            if (ny >= grid.cells_y()) {
              if (!d.periodic_y) continue;
              ny -= grid.cells_y();
            }
            EXPECT_TRUE(written.insert(ny).second) << "row " << ny << " written twice";
          }
        }
      }
      for (const int count : seen)
        EXPECT_EQ(count, 1);
    }
  }
}

// Along a closed axis there is no wrap: the grid finds exactly the pairs of a plain
// (not minimum-image) search, with zero shift, in a closed box and in a channel periodic in
// x only; points on the closed edges included (wall particles sit there), and boxes
// narrower than 3 support radii along the closed axis are accepted.
// Where stencil_advances(cx) says so, the stencil and the forward stencil of a cell are
// exactly those of the cell before it in its row moved one cell along x (the sweeps rely on
// it), on periodic and closed axes and for every subdivision; and it says so for every
// column but the 2s + 1 at the row's ends.
TEST(NeighborGrid, StencilAdvancesAlongARowAwayFromTheEdges) {
  auto same = [](const Stencil& a, const Stencil& b) {
    if (a.size() != b.size()) return false;
    for (int k = 0; k < a.size(); ++k) {
      const StencilSegment &p = a.begin()[k], &q = b.begin()[k];
      if (p.first_cell != q.first_cell || p.last_cell != q.last_cell || p.shift_x != q.shift_x ||
          p.shift_y != q.shift_y) {
        return false;
      }
    }
    return true;
  };
  for (const bool periodic : {true, false}) {
    Domain d;
    d.width = 1.3;
    d.height = 0.9;
    d.periodic_x = d.periodic_y = periodic;
    for (const int subdivision : {1, 2, 3, 4}) {
      const NeighborGrid grid(d, 0.1, subdivision);
      int advancing = 0;
      for (int cy = 0; cy < grid.cells_y(); ++cy) {
        for (int cx = 1; cx < grid.cells_x(); ++cx) {
          if (!grid.stencil_advances(cx)) continue;
          if (cy == 0) ++advancing;
          const auto cell = static_cast<std::uint32_t>(cy * grid.cells_x() + cx);
          Stencil forward = grid.forward_stencil(cell - 1), full = grid.stencil(cell - 1);
          forward.advance();
          full.advance();
          EXPECT_TRUE(same(forward, grid.forward_stencil(cell))) << cx << "," << cy;
          EXPECT_TRUE(same(full, grid.stencil(cell))) << cx << "," << cy;
        }
      }
      EXPECT_EQ(advancing, grid.cells_x() - 2 * subdivision - 1)
          << "periodic " << periodic << ", s " << subdivision;
    }
  }
}

TEST(NeighborGrid, ClosedAxesHaveNoWrap) {
  std::mt19937_64 random(99);
  for (const bool periodic_x : {false, true}) {
    for (const double height : {1.0, 0.25}) {
      Domain d;
      d.width = 1.0;
      d.height = height;
      d.periodic_x = periodic_x;
      d.periodic_y = false;
      const double radius = 0.1;
      std::uniform_real_distribution<double> ux(0.0, d.width), uy(0.0, d.height);
      std::vector<double> x(400), y(400);
      for (std::size_t k = 0; k < x.size(); ++k) {
        x[k] = ux(random);
        y[k] = uy(random);
      }
      x[0] = 0.0, y[0] = 0.0;
      x[1] = d.width, y[1] = d.height;  // on the far edges: clamped into the edge cells
      x[2] = 0.5, y[2] = d.height;
      PairSet expected;
      for (std::uint32_t i = 0; i < x.size(); ++i) {
        for (std::uint32_t j = 0; j < x.size(); ++j) {
          const double dx = periodic_x ? std::remainder(x[i] - x[j], d.width) : x[i] - x[j];
          const double dy = y[i] - y[j];
          if (dx * dx + dy * dy < radius * radius) expected.insert({i, j});
        }
      }
      for (const int subdivision : {1, 2}) {
        NeighborGrid grid(d, radius, subdivision);
        grid.build(x.data(), y.data(), x.size());
        PairSet found;
        for (std::uint32_t i = 0; i < x.size(); ++i) {
          grid.for_each_candidate(
              grid.particle_cell()[i], [&](std::uint32_t j, double sx, double sy) {
                EXPECT_EQ(sy, 0.0);
                if (!periodic_x) {
                  EXPECT_EQ(sx, 0.0);
                }
                const double dx = (x[i] - x[j]) - sx, dy = (y[i] - y[j]) - sy;
                if (dx * dx + dy * dy < radius * radius) {
                  EXPECT_TRUE(found.insert({i, j}).second) << "pair visited twice";
                }
              });
        }
        EXPECT_EQ(found, expected) << "periodic_x " << periodic_x << ", height " << height
                                   << ", subdivision " << subdivision;
      }
    }
  }
  Domain thin;
  thin.height = 0.15;
  thin.periodic_y = false;
  EXPECT_NO_THROW(NeighborGrid(thin, 0.1));  // 1.5 support radii along the closed y
  thin.periodic_y = true;
  EXPECT_THROW(NeighborGrid(thin, 0.1), std::invalid_argument);
}

// Minimum image is exactly antisymmetric, which makes pair forces cancel to round-off.
TEST(NeighborGrid, MinimumImageIsAntisymmetric) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> u(-0.999, 0.999);
  for (int k = 0; k < 10000; ++k) {
    const double d = u(random);
    EXPECT_EQ(min_image(-d, 1.0, 0.5), -min_image(d, 1.0, 0.5));
    EXPECT_LE(std::abs(min_image(d, 1.0, 0.5)), 0.5);
  }
}

// A box narrower than 3 cells is refused: the 3x3 stencil would visit a cell twice.
TEST(NeighborGrid, RefusesBoxesNarrowerThanThreeCells) {
  Domain d;
  d.width = 0.5;
  d.height = 1.0;
  EXPECT_THROW(NeighborGrid(d, 0.2), std::invalid_argument);
  EXPECT_NO_THROW(NeighborGrid(d, 0.16));
}

// A smoothing length tiny against the box is refused before anything is allocated, with a
// message naming it, instead of overflowing the int cell count (65536 x 65536 cells here:
// 2^32, once a crash in the pair sweeps).
TEST(NeighborGrid, RefusesMoreCellsThanTheBound) {
  Domain d;  // the unit square, periodic
  const double h = 0.0015258672648066345 * 0.01;
  try {
    NeighborGrid grid(d, 2.0 * h);
    ADD_FAILURE() << "a grid of " << grid.cells_x() << " x " << grid.cells_y() << " was built";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("smoothing_length"), std::string::npos) << what;
    EXPECT_NE(what.find("65536 x 65536"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(kMaxGridCells)), std::string::npos) << what;
  }
  EXPECT_THROW(NeighborGrid(d, 1e-300), std::invalid_argument);  // no overflow for any ratio
  d.width = 1e300;
  d.periodic_x = false;
  EXPECT_THROW(NeighborGrid(d, 1.0), std::invalid_argument);
  // The largest square grid within the bound is built: 16384^2 = 2^28 cells.
  Domain square;
  square.width = square.height = 16384.0;
  const NeighborGrid largest(square, 2.0);
  EXPECT_EQ(std::int64_t{largest.cell_count()}, kMaxGridCells);
  square.width = 16385.0;
  EXPECT_THROW(NeighborGrid(square, 2.0), std::invalid_argument);
}

// A position far outside the grid lands in an edge cell (clamped before the conversion),
// a NaN one in cell 0.
TEST(NeighborGrid, FarPositionsLandInEdgeCells) {
  Domain d;
  d.periodic_x = d.periodic_y = false;
  const NeighborGrid grid(d, 0.2);
  EXPECT_EQ(grid.cell_of(-1e300, -1e300), 0);
  EXPECT_EQ(grid.cell_of(1e300, 1e300), grid.cell_count() - 1);
  EXPECT_EQ(grid.cell_of(1e300, -0.5), grid.cells_x() - 1);
  EXPECT_EQ(grid.cell_of(std::nan(""), std::nan("")), 0);  // a diverged particle
}

// The one periodic wrap: values inside the period unchanged, others wrapped with
// v - L floor(v / L), and a tiny negative value that rounds up to L becomes 0.
TEST(NeighborGrid, WrapPeriodicKeepsInsideValuesAndWrapsOthers) {
  EXPECT_EQ(wrap_periodic(0.25, 1.0), 0.25);
  EXPECT_EQ(wrap_periodic(0.0, 3.0), 0.0);
  EXPECT_EQ(wrap_periodic(std::nextafter(3.0, 0.0), 3.0), std::nextafter(3.0, 0.0));
  EXPECT_EQ(wrap_periodic(3.0, 3.0), 0.0);
  EXPECT_EQ(wrap_periodic(3.5, 3.0), 3.5 - 3.0 * std::floor(3.5 / 3.0));
  EXPECT_EQ(wrap_periodic(-0.5, 3.0), -0.5 - 3.0 * std::floor(-0.5 / 3.0));
  EXPECT_EQ(wrap_periodic(-1e-20, 3.0), 0.0);  // -1e-20 + 3 rounds to 3
  EXPECT_EQ(wrap_periodic(7.25, 1.0), 0.25);
}

// The counting sort is stable: within a cell, indices ascend (determinism of sums).
TEST(NeighborGrid, SortIsStableWithinCells) {
  Domain d;
  std::vector<double> x, y;
  for (int k = 0; k < 100; ++k) {
    x.push_back(0.01 * (k % 10));
    y.push_back(0.01 * (k / 10));
  }
  NeighborGrid grid(d, 0.25);
  grid.build(x.data(), y.data(), x.size());
  const auto& start = grid.cell_start();
  for (int c = 0; c < grid.cell_count(); ++c) {
    EXPECT_TRUE(
        std::is_sorted(grid.sorted().begin() + start[c], grid.sorted().begin() + start[c + 1]));
  }
}

}  // namespace
}  // namespace sph

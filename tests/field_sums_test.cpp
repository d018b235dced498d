// The field mode's sums (render/field_sums.hpp) against a direct double-precision
// evaluation of Monaghan's cubic spline (METHOD.md "Kernel"), and the physical facts the
// picture rests on: a full lattice's sum V W is 1 (the kernel's normalisation), a splat
// adds nothing beyond 2h, and splats off the grid add nothing at all.
#include "render/field_sums.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

namespace sph::render::detail {
namespace {

double spline(double r, double h) {
  const double q = r / h;
  const double f = q <= 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q
                            : (q < 2.0 ? 0.25 * std::pow(2.0 - q, 3) : 0.0);
  return 10.0 / (7.0 * std::numbers::pi * h * h) * f;
}

// 300 random splats on a 97 x 61 grid: every point's sums equal the double-precision sums
// to 1e-5 of the largest (single precision, a few hundred terms: measured 5.5e-7).
TEST(FieldSums, EqualTheKernelSumsAtEveryPoint) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-0.2, 1.2), val(-1.0, 1.0), vol(0.5e-3, 2e-3);
  std::vector<float> splats;
  for (int k = 0; k < 300; ++k) {
    for (double v : {pos(rng), pos(rng), val(rng), vol(rng)})
      splats.push_back(static_cast<float>(v));
  }
  const SampleGrid grid{97, 61, 0.005, -0.01, 0.0102, 0.0165};
  const double h = 0.037;
  FieldSums field;
  const std::vector<float>& sums = field.accumulate(splats, h, grid);
  ASSERT_EQ(sums.size(), 2u * 97 * 61);
  double worst = 0.0, largest = 0.0;
  std::vector<double> exact(sums.size(), 0.0);
  for (int j = 0; j < grid.height; ++j) {
    for (int i = 0; i < grid.width; ++i) {
      const double x = grid.x0 + i * grid.step_x, y = grid.y0 + j * grid.step_y;
      double a = 0.0, w = 0.0;
      for (std::size_t k = 0; k < splats.size(); k += 4) {
        const double wk = splats[k + 3] * spline(std::hypot(x - splats[k], y - splats[k + 1]), h);
        a += wk * splats[k + 2];
        w += wk;
      }
      const auto p = 2 * static_cast<std::size_t>(j * grid.width + i);
      exact[p] = a;
      exact[p + 1] = w;
      largest = std::max({largest, std::abs(a), w});
    }
  }
  for (std::size_t p = 0; p < sums.size(); ++p)
    worst = std::max(worst, std::abs(sums[p] - exact[p]));
  EXPECT_GT(largest, 0.5);  // the splats do reach the grid
  EXPECT_LE(worst, 1e-5 * largest);
  RecordProperty("worst_relative_error", std::to_string(worst / largest));
  std::printf("field sums: worst error %.3g of the largest sum %.3g\n", worst / largest, largest);
}

// A square lattice of spacing dx with V = dx^2 and h = 1.3 dx: sum V W = 1 within 1 % at
// points whose support is full (the spline's partition of unity on a lattice; measured
// 0.11 %), and sum V A W / sum V W = A for a constant A to float rounding (1.2e-6).
TEST(FieldSums, LatticeWeightsAreOneAndConstantsAreKept) {
  const double dx = 0.02, h = 1.3 * dx;
  std::vector<float> splats;
  for (int j = 0; j < 50; ++j) {
    for (int i = 0; i < 50; ++i) {
      for (double v : {(i + 0.5) * dx, (j + 0.5) * dx, 2.5, dx * dx})
        splats.push_back(static_cast<float>(v));
    }
  }
  const SampleGrid grid{41, 41, 0.1, 0.1, 0.008, 0.008};  // [0.1, 0.42]^2: full supports
  FieldSums field;
  const std::vector<float>& sums = field.accumulate(splats, h, grid);
  double worst_weight = 0.0, worst_ratio = 0.0;
  for (std::size_t p = 0; p < sums.size(); p += 2) {
    EXPECT_NEAR(sums[p + 1], 1.0, 0.01) << p;
    EXPECT_NEAR(sums[p] / sums[p + 1], 2.5, 1e-5) << p;
    worst_weight = std::max(worst_weight, std::abs(sums[p + 1] - 1.0));
    worst_ratio = std::max(worst_ratio, std::abs(sums[p] / sums[p + 1] - 2.5));
  }
  std::printf("lattice: |sum V W - 1| <= %.3g, |A - 2.5| <= %.3g\n", worst_weight, worst_ratio);
}

// One splat: nothing at or beyond 2h, something just inside; splats off the grid (and NaN
// positions) add nothing and do not fail, and a second frame does not keep the first's.
TEST(FieldSums, SupportIsTwoHAndOffGridSplatsAddNothing) {
  const double h = 0.1;
  const SampleGrid grid{101, 1, -0.5, 0.0, 0.01, 1.0};  // x in [-0.5, 0.5] on y = 0
  FieldSums field;
  const std::vector<float> one =
      field.accumulate(std::vector<float>{0.0f, 0.0f, 1.0f, 1.0f}, h, grid);
  for (int i = 0; i < grid.width; ++i) {
    const double r = std::abs(grid.x0 + i * grid.step_x);
    if (r >= 2.0 * h - 1e-9) {
      EXPECT_EQ(one[2 * i + 1], 0.0f) << r;
    } else {
      EXPECT_GT(one[2 * i + 1], 0.0f) << r;
    }
  }
  // The same object again (its buffers reused): the first frame's sums are gone.
  const float nan = std::nanf("");
  const std::vector<float>& sums = field.accumulate(
      std::vector<float>{5.0f, 0.0f, 1.0f, 1.0f, -5.0f, 0.0f, 1.0f, 1.0f, nan, 0.0f, 1.0f, 1.0f}, h,
      grid);
  ASSERT_EQ(sums.size(), one.size());
  EXPECT_TRUE(std::all_of(sums.begin(), sums.end(), [](float v) { return v == 0.0f; }));
}

}  // namespace
}  // namespace sph::render::detail

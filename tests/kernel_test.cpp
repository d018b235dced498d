// The cubic spline in 2-D (METHOD.md "Kernel", erratum 1) and the Wendland C2 and C4
// kernels beside it (Kernel, spline_pieces.hpp).
#include "sph/kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sph/config.hpp"

namespace sph {
namespace {

// Erratum 1: with the 10/(7 pi h^2) normalisation the kernel integrates to 1 over the
// plane. Radial quadrature int_0^{2h} W(r) 2 pi r dr by Simpson's rule, 20000 intervals:
// quadrature error ~1e-12, tolerance 1e-9.
TEST(CubicSpline, IntegratesToOneOverThePlane) {
  for (const double h : {0.013, 0.5, 2.0}) {
    const CubicSpline kernel(h);
    const int n = 20000;
    const double b = kernel.support_radius(), step = b / n;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double r = k * step;
      const double weight = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      sum += weight * kernel.value(r) * 2.0 * std::numbers::pi * r;
    }
    EXPECT_NEAR(sum * step / 3.0, 1.0, 1e-9) << "h = " << h;
  }
}

// The wrong 3-D-like normalisation 10/(7 pi h^3) of the original would integrate to 1/h.
TEST(CubicSpline, NormalisationScalesAsOneOverHSquared) {
  const CubicSpline a(1.0), b(0.5);
  EXPECT_NEAR(b.value(0.0) / a.value(0.0), 4.0, 1e-14);
  EXPECT_NEAR(a.value(0.0), 10.0 / (7.0 * std::numbers::pi), 1e-15);
}

// dW/dr equals the central finite difference of W (step 1e-6 h, error ~1e-10 relative)
// everywhere, including across q = 1 where the pieces join with a continuous derivative.
TEST(CubicSpline, DerivativeIsTheFiniteDifferenceOfW) {
  const double h = 0.7;
  const CubicSpline kernel(h);
  for (double q = 0.05; q < 2.0; q += 0.0137) {
    const double r = q * h, e = 1e-6 * h;
    const double fd = (kernel.value(r + e) - kernel.value(r - e)) / (2 * e);
    EXPECT_NEAR(kernel.derivative(r), fd, 1e-7 * std::abs(kernel.derivative(h)) + 1e-9)
        << "q = " << q;
    // The gradient factor times r is the derivative.
    EXPECT_NEAR(kernel.gradient_factor(r) * r, kernel.derivative(r), 1e-12);
  }
}

// Compact support: zero at and beyond 2h, and the gradient vanishes there too.
TEST(CubicSpline, VanishesBeyondTheSupport) {
  const CubicSpline kernel(0.3);
  EXPECT_EQ(kernel.value(0.6), 0.0);
  EXPECT_EQ(kernel.value(0.61), 0.0);
  EXPECT_EQ(kernel.derivative(0.61), 0.0);
  EXPECT_NEAR(kernel.value(0.6 - 1e-9), 0.0, 1e-20);
}

// The gradient points from j to i with a negative factor: the kernel decreases outward,
// so grad_i W_ij is opposite to r_i - r_j (METHOD.md "Sign").
TEST(CubicSpline, GradientFactorIsNegativeInsideTheSupport) {
  const CubicSpline kernel(1.0);
  for (double r = 0.0; r < 2.0; r += 0.1)
    EXPECT_LT(kernel.gradient_factor(r), 0.0) << r;
}

// On a regular square lattice, sum_j W_ij dx^2 ~ 1 and sum_j grad W_ij = 0 (symmetry).
TEST(CubicSpline, LatticeSumsApproximateUnityAndZeroGradient) {
  const double dx = 0.1, h = 1.3 * dx;
  const CubicSpline kernel(h);
  double sum = 0.0, gx = 0.0, gy = 0.0;
  for (int i = -4; i <= 4; ++i) {
    for (int j = -4; j <= 4; ++j) {
      const double rx = -i * dx, ry = -j * dx, r = std::hypot(rx, ry);
      sum += kernel.value(r) * dx * dx;
      gx += kernel.gradient_factor(r) * rx;
      gy += kernel.gradient_factor(r) * ry;
    }
  }
  EXPECT_NEAR(sum, 1.0, 5e-3);  // the discrete sum of a smooth kernel, h/dx = 1.3
  EXPECT_NEAR(gx, 0.0, 1e-12);
  EXPECT_NEAR(gy, 0.0, 1e-12);
}

constexpr KernelKind kWendland[] = {KernelKind::wendland_c2, KernelKind::wendland_c4};

// Wendland C2 and C4 integrate to 1 over the plane: the same quadrature as the spline's.
TEST(WendlandKernel, IntegratesToOneOverThePlane) {
  for (const KernelKind kind : kWendland) {
    for (const double h : {0.013, 0.5, 2.0}) {
      const Kernel kernel(kind, h);
      const int n = 20000;
      const double b = kernel.support_radius(), step = b / n;
      double sum = 0.0;
      for (int k = 0; k <= n; ++k) {
        const double r = k * step;
        const double weight = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        sum += weight * kernel.value(r) * 2.0 * std::numbers::pi * r;
      }
      EXPECT_NEAR(sum * step / 3.0, 1.0, 1e-9) << to_string(kind) << " h = " << h;
    }
  }
}

// W(0) = sigma / h^2 with sigma = 7/(4 pi) (C2) and 9/(4 pi) (C4): f(0) = 1, the self term
// the density sweep adds; and 1/h^2 scaling.
TEST(WendlandKernel, PeakIsSigmaOverHSquared) {
  EXPECT_NEAR(Kernel(KernelKind::wendland_c2, 1.0).value(0.0), 7.0 / (4.0 * std::numbers::pi),
              1e-15);
  EXPECT_NEAR(Kernel(KernelKind::wendland_c4, 1.0).value(0.0), 9.0 / (4.0 * std::numbers::pi),
              1e-15);
  for (const KernelKind kind : kWendland) {
    EXPECT_NEAR(Kernel(kind, 0.5).value(0.0) / Kernel(kind, 1.0).value(0.0), 4.0, 1e-14);
    EXPECT_EQ(Kernel(kind, 1.0).sigma() / (1.0 * 1.0), Kernel(kind, 1.0).value(0.0));
  }
}

// dW/dr equals the central finite difference of W, and F r = dW/dr, on all of (0, 2h).
TEST(WendlandKernel, DerivativeIsTheFiniteDifferenceOfW) {
  for (const KernelKind kind : kWendland) {
    const double h = 0.7;
    const Kernel kernel(kind, h);
    for (double q = 0.05; q < 2.0; q += 0.0137) {
      const double r = q * h, e = 1e-6 * h;
      const double fd = (kernel.value(r + e) - kernel.value(r - e)) / (2 * e);
      EXPECT_NEAR(kernel.derivative(r), fd, 1e-7 * std::abs(kernel.derivative(h)) + 1e-9)
          << to_string(kind) << " q = " << q;
      EXPECT_NEAR(kernel.gradient_factor(r) * r, kernel.derivative(r), 1e-12);
      EXPECT_LT(kernel.gradient_factor(r), 0.0);
    }
    EXPECT_LT(kernel.gradient_factor(0.0), 0.0);  // finite at r = 0
  }
}

// Compact support: zero at and beyond 2h, value and gradient.
TEST(WendlandKernel, VanishesBeyondTheSupport) {
  for (const KernelKind kind : kWendland) {
    const Kernel kernel(kind, 0.3);
    EXPECT_EQ(kernel.value(0.6), 0.0);
    EXPECT_EQ(kernel.value(0.61), 0.0);
    EXPECT_EQ(kernel.gradient_factor(0.6), 0.0);
    EXPECT_EQ(kernel.gradient_factor(0.61), 0.0);
    EXPECT_NEAR(kernel.value(0.6 - 1e-9), 0.0, 1e-20);
  }
}

// The spline as a Kernel is CubicSpline bit for bit, and the branch-free shape of the
// sweeps (spline_pieces.hpp) equals the piecewise form to round-off, for every kernel.
TEST(Kernel, SplineKindIsCubicSplineAndShapesMatch) {
  const double h = 0.37;
  const CubicSpline spline(h);
  const Kernel kernel(spline);
  EXPECT_EQ(kernel.kind(), KernelKind::cubic_spline);
  for (double r = 0.0; r < 0.8; r += 0.0011) {
    EXPECT_EQ(kernel.value(r), spline.value(r));
    EXPECT_EQ(kernel.gradient_factor(r), spline.gradient_factor(r));
    EXPECT_NEAR(SplineShape::kSigma / (h * h) * SplineShape::value(r / h), spline.value(r),
                1e-14 * spline.value(0.0));
    EXPECT_NEAR(SplineShape::gradient_factor(r, r / h, SplineShape::kSigma / (h * h * h), 1.0 / h),
                r > 0.0 ? spline.gradient_factor(r) : 0.0,
                1e-12 * std::abs(spline.gradient_factor(0.0)));
  }
}

}  // namespace
}  // namespace sph

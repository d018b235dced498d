#pragma once
/// \file spline_pieces.hpp
/// The kernels' shape functions written branch-free, for the pair sweeps (on SIMD vectors
/// or plain doubles) and the wall sweeps: the cubic spline and the Wendland C2 and C4
/// kernels of kernel.hpp, each as a shape policy the sweeps are instantiated with.

#include <algorithm>
#include <numbers>

namespace sph {

/// Branch-free cubic spline pieces (METHOD.md "Kernel"): with t = max(2 - q, 0) and
/// s = max(1 - q, 0), f(q) = t^3/4 - s^3 and f'(q) = -3 t^2/4 + 3 s^2 on all of q >= 0,
/// zero beyond the support. Equal to the piecewise forms of kernel.hpp. T is double or a
/// std::experimental::simd of doubles (whose max is found by argument-dependent lookup).
template <class T>
[[gnu::always_inline]] inline T spline_value(T q) {
  using std::max;
  const T t = max(T(2.0) - q, T(0.0)), s = max(T(1.0) - q, T(0.0));
  return 0.25 * t * t * t - s * s * s;
}
template <class T>
[[gnu::always_inline]] inline T spline_derivative(T q) {
  using std::max;
  const T t = max(T(2.0) - q, T(0.0)), s = max(T(1.0) - q, T(0.0));
  return -0.75 * t * t + 3.0 * s * s;
}

/// The kernels a scene may choose (particles.kernel).
enum class KernelKind {
  cubic_spline,  ///< Monaghan's M4 spline (METHOD.md "Kernel"), the assignment's kernel
  wendland_c2,   ///< Wendland (1995) C2 in 2-D
  wendland_c4,   ///< Wendland (1995) C4 in 2-D
};

/// A kernel's shape as the sweeps use it: W = kSigma / h^2 value(q), and the gradient
/// factor F(r) = (dW/dr) / r [1/length^4] of grad_i W_ij = F (r_i - r_j), from
/// gradient_norm = kSigma / h^3 and 1/h. All three have value(0) = 1 (the density sweep's
/// self term) and support q <= 2.
struct SplineShape {
  static constexpr KernelKind kind = KernelKind::cubic_spline;
  static constexpr double kSigma = 10.0 / (7.0 * std::numbers::pi);
  template <class T>
  [[gnu::always_inline]] static T value(T q) {
    return spline_value(q);
  }
  /// sigma/h^3 f'(q) / r; f'(0) = 0, so the guard on r makes F = 0 for coincident particles.
  template <class T>
  [[gnu::always_inline]] static T gradient_factor(T r, T q, double gradient_norm, double) {
    using std::max;
    return gradient_norm * spline_derivative(q) / max(r, T(1e-300));
  }
};

/// a = max(1 - q/2, 0), the factor both Wendland kernels are powers of.
template <class T>
[[gnu::always_inline]] inline T wendland_base(T q) {
  using std::max;
  return max(T(1.0) - 0.5 * q, T(0.0));
}

/// Wendland (1995) C2 in 2-D with support 2h (Dehnen & Aly 2012, table 1, rescaled from
/// support H = 2h): f(q) = (1 - q/2)^4 (1 + 2q), sigma = 7 / (4 pi). Then
/// f'(q) = -5 q (1 - q/2)^3, so f'(q)/q = -5 (1 - q/2)^3 is finite at q = 0 and F needs no
/// division by r.
struct WendlandC2Shape {
  static constexpr KernelKind kind = KernelKind::wendland_c2;
  static constexpr double kSigma = 7.0 / (4.0 * std::numbers::pi);
  template <class T>
  [[gnu::always_inline]] static T value(T q) {
    const T a = wendland_base(q), a2 = a * a;
    return a2 * a2 * (1.0 + 2.0 * q);
  }
  template <class T>
  [[gnu::always_inline]] static T gradient_factor(T, T q, double gradient_norm, double inv_h) {
    const T a = wendland_base(q);
    return (gradient_norm * inv_h) * (-5.0 * (a * a * a));
  }
};

/// Wendland (1995) C4 in 2-D with support 2h (Dehnen & Aly 2012, table 1, rescaled):
/// f(q) = (1 - q/2)^6 (1 + 3q + 35 q^2 / 12), sigma = 9 / (4 pi);
/// f'(q)/q = -(14/3) (1 + 5q/2) (1 - q/2)^5.
struct WendlandC4Shape {
  static constexpr KernelKind kind = KernelKind::wendland_c4;
  static constexpr double kSigma = 9.0 / (4.0 * std::numbers::pi);
  template <class T>
  [[gnu::always_inline]] static T value(T q) {
    const T a = wendland_base(q), a3 = a * a * a;
    return a3 * a3 * (1.0 + q * (3.0 + q * (35.0 / 12.0)));
  }
  template <class T>
  [[gnu::always_inline]] static T gradient_factor(T, T q, double gradient_norm, double inv_h) {
    const T a = wendland_base(q), a2 = a * a;
    return (gradient_norm * inv_h) * ((-14.0 / 3.0) * (1.0 + 2.5 * q) * (a2 * a2 * a));
  }
};

/// f(shape) with the shape policy of `kind`.
template <class F>
decltype(auto) with_shape(KernelKind kind, F&& f) {
  switch (kind) {
    case KernelKind::wendland_c2:
      return f(WendlandC2Shape{});
    case KernelKind::wendland_c4:
      return f(WendlandC4Shape{});
    case KernelKind::cubic_spline:
      break;
  }
  return f(SplineShape{});
}

}  // namespace sph

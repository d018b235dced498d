#pragma once
/// \file spline_pieces.hpp
/// The cubic spline's shape function written branch-free, for the pair sweeps (on SIMD
/// vectors or plain doubles) and the wall sweeps.

#include <algorithm>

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

}  // namespace sph

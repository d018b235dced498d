#pragma once
/// \file kernel.hpp
/// Monaghan's cubic spline in two dimensions, METHOD.md "Kernel" (with erratum 1:
/// W carries 1/h^2 and its gradient 1/h^3, so that the integral of W over the plane is 1),
/// and the kernel a scene chooses (Kernel: the spline or a Wendland kernel, spline_pieces.hpp).

#include <numbers>

#include "spline_pieces.hpp"

namespace sph {

/// W(r, h) = sigma/h^2 f(q), q = r/h, sigma = 10/(7 pi), support radius 2h.
class CubicSpline {
 public:
  explicit CubicSpline(double smoothing_length)
      : h_(smoothing_length),
        inv_h_(1.0 / smoothing_length),
        value_norm_(kSigma / (smoothing_length * smoothing_length)),
        gradient_norm_(kSigma / (smoothing_length * smoothing_length * smoothing_length)) {}

  static constexpr double kSigma = 10.0 / (7.0 * std::numbers::pi);

  double smoothing_length() const { return h_; }
  double support_radius() const { return 2.0 * h_; }

  /// W(r, h) [1/length^2].
  double value(double r) const {
    const double q = r * inv_h_;
    if (q <= 1.0) return value_norm_ * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    if (q <= 2.0) {
      const double t = 2.0 - q;
      return value_norm_ * 0.25 * t * t * t;
    }
    return 0.0;
  }

  /// dW/dr = sigma/h^3 f'(q) [1/length^3].
  double derivative(double r) const {
    const double q = r * inv_h_;
    if (q <= 1.0) return gradient_norm_ * (-3.0 * q + 2.25 * q * q);
    if (q <= 2.0) {
      const double t = 2.0 - q;
      return gradient_norm_ * (-0.75 * t * t);
    }
    return 0.0;
  }

  /// F(r) with grad_i W_ij = F(r_ij) (r_i - r_j), i.e. F = (dW/dr) / r [1/length^4].
  /// For q <= 1, f'(q)/q = -3 + 2.25 q is finite, so F(0) is finite and no division by
  /// r is needed where particles overlap.
  double gradient_factor(double r) const {
    const double q = r * inv_h_;
    if (q <= 1.0) return gradient_norm_ * inv_h_ * (-3.0 + 2.25 * q);
    if (q <= 2.0) {
      const double t = 2.0 - q;
      return gradient_norm_ * (-0.75 * t * t) / r;
    }
    return 0.0;
  }

 private:
  double h_;
  double inv_h_;
  double value_norm_;
  double gradient_norm_;
};

/// The kernel of a run (particles.kernel): the cubic spline (whose values are CubicSpline's,
/// bit for bit) or Wendland's C2 or C4 (spline_pieces.hpp), all with support radius 2h and
/// W = sigma/h^2 f(q). The Wendland kernels have a non-negative Fourier transform, so no
/// pairing instability at any h/dx (Dehnen & Aly 2012); they need a larger h/dx than the
/// spline for the same accuracy (Dehnen & Aly: h/dx ~ 1.6 to 2 for C2 at support 2h).
class Kernel {
 public:
  Kernel(KernelKind kind, double smoothing_length)
      : kind_(kind), spline_(smoothing_length), inv_h_(1.0 / smoothing_length) {}
  /// The cubic spline of `spline`'s h.
  Kernel(const CubicSpline& spline)  // NOLINT(google-explicit-constructor): a spline is a kernel
      : Kernel(KernelKind::cubic_spline, spline.smoothing_length()) {}

  KernelKind kind() const { return kind_; }
  double smoothing_length() const { return spline_.smoothing_length(); }
  double support_radius() const { return spline_.support_radius(); }
  /// sigma of W = sigma/h^2 f(q): 10/(7 pi), 7/(4 pi) or 9/(4 pi).
  double sigma() const {
    return with_shape(kind_, [](auto shape) { return decltype(shape)::kSigma; });
  }

  /// W(r, h) [1/length^2].
  double value(double r) const {
    if (kind_ == KernelKind::cubic_spline) return spline_.value(r);
    const double h = smoothing_length();
    return with_shape(kind_, [&](auto shape) {
      return decltype(shape)::kSigma / (h * h) * shape.value(r * inv_h_);
    });
  }
  /// F(r) = (dW/dr) / r with grad_i W_ij = F (r_i - r_j) [1/length^4]; finite at r = 0.
  double gradient_factor(double r) const {
    if (kind_ == KernelKind::cubic_spline) return spline_.gradient_factor(r);
    const double h = smoothing_length();
    return with_shape(kind_, [&](auto shape) {
      return shape.gradient_factor(r, r * inv_h_, decltype(shape)::kSigma / (h * h * h), inv_h_);
    });
  }
  /// dW/dr [1/length^3].
  double derivative(double r) const {
    return kind_ == KernelKind::cubic_spline ? spline_.derivative(r) : gradient_factor(r) * r;
  }

 private:
  KernelKind kind_;
  CubicSpline spline_;
  double inv_h_;
};

}  // namespace sph

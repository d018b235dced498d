#pragma once
/// \file eos.hpp
/// Equations of state (S-15) and (S-16) with their internal energy u(rho),
/// du/drho = p/rho^2, u(rho0) = 0 (METHOD.md "Energy").

#include <cmath>

#include "config.hpp"

namespace sph {

class EquationOfStateModel {
 public:
  explicit EquationOfStateModel(const FluidParams& fluid)
      : kind_(fluid.eos),
        rest_density_(fluid.rest_density),
        gamma_(fluid.gamma),
        c2_over_gamma_(fluid.sound_speed * fluid.sound_speed / fluid.gamma),
        // (S-16): p0 = rho0 c0^2 / gamma gives sound speed c0 at rho0.
        reference_pressure_(fluid.rest_density * fluid.sound_speed * fluid.sound_speed /
                            fluid.gamma),
        background_pressure_(fluid.background_pressure),
        whole_gamma_(fluid.gamma >= 1.0 && fluid.gamma <= kMaxWholeGamma &&
                             fluid.gamma == std::floor(fluid.gamma)
                         ? static_cast<int>(fluid.gamma)
                         : -1) {}

  /// pb of FluidParams::background_pressure, subtracted from p in the momentum equation.
  double background_pressure() const { return background_pressure_; }

  /// p(rho) [mass/time^2].
  double pressure(double density) const {
    if (kind_ == EquationOfState::isothermal) return c2_over_gamma_ * density;  // (S-15)
    return reference_pressure_ * (power(density / rest_density_, 0) - 1.0);     // (S-16)
  }

  /// rho(p), the inverse of pressure() [mass/length^2]: gamma p / c^2 for (S-15),
  /// rho0 (1 + p/p0)^(1/gamma) for (S-16). NaN where no density has that pressure
  /// (p < 0 for (S-15), p <= -p0 for (S-16)).
  double density(double pressure) const {
    if (kind_ == EquationOfState::isothermal) {
      return pressure >= 0.0 ? pressure / c2_over_gamma_ : std::nan("");  // (S-15)
    }
    const double base = 1.0 + pressure / reference_pressure_;  // (S-16)
    return base > 0.0 ? rest_density_ * std::pow(base, 1.0 / gamma_) : std::nan("");
  }

  /// u(rho), specific internal energy [length^2/time^2], zero at rho0, with
  /// du/drho = (p - pb)/rho^2: the background pressure pb adds pb (1/rho - 1/rho0).
  double internal_energy(double density) const {
    const double background = background_pressure_ * (1.0 / density - 1.0 / rest_density_);
    if (kind_ == EquationOfState::isothermal) {
      // (c^2/gamma) ln(rho/rho0)
      return c2_over_gamma_ * std::log(density / rest_density_) + background;
    }
    // (p0/rho0) [ (rho/rho0)^(gamma-1)/(gamma-1) + rho0/rho ] - (p0/rho0) [1/(gamma-1) + 1]
    const double ratio = density / rest_density_;
    const double scale = reference_pressure_ / rest_density_;
    return scale * ((power(ratio, 1) - 1.0) / (gamma_ - 1.0) + 1.0 / ratio - 1.0) + background;
  }

  /// dp/drho, the square of the speed of small waves [length^2/time^2].
  double sound_speed_squared(double density) const {
    if (kind_ == EquationOfState::isothermal) return c2_over_gamma_;
    return reference_pressure_ * gamma_ * power(density / rest_density_, 1) / rest_density_;
  }

 private:
  /// The largest gamma that power() raises to by multiplication.
  static constexpr double kMaxWholeGamma = 16.0;
  /// ratio^(gamma - less), less = 0 or 1: for a whole gamma (Tait's usual 7) by binary powers,
  /// multiplications only (ratio^7: four), within a few ulp of std::pow at a small fraction
  /// of its time (pow was a sixth of a Tait run's step); else std::pow.
  double power(double ratio, int less) const {
    if (whole_gamma_ < 0) return std::pow(ratio, gamma_ - less);
    double result = 1.0, base = ratio;
    for (int n = whole_gamma_ - less; n > 0; n >>= 1) {
      if (n & 1) result *= base;
      if (n > 1) base *= base;
    }
    return result;
  }

  EquationOfState kind_;
  double rest_density_;
  double gamma_;
  double c2_over_gamma_;
  double reference_pressure_;
  double background_pressure_;
  int whole_gamma_;  ///< gamma where it is whole and in [1, kMaxWholeGamma], else -1
};

}  // namespace sph

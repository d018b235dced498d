#include "render/color_range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/eos.hpp"

namespace sph::render {

namespace {

bool finite_and_ordered(const std::pair<double, double>& range) {
  return std::isfinite(range.first) && std::isfinite(range.second) && range.first < range.second;
}

/// lo -/+ max(1e-3 |lo|, 1e-12), an end that overflows staying at lo: a finite range with
/// min < max about a value lo that all particles share.
std::pair<double, double> widened(double lo) {
  const double half = std::max(1e-3 * std::abs(lo), 1e-12);
  const double below = lo - half, above = lo + half;
  return {std::isfinite(below) ? below : lo, std::isfinite(above) ? above : lo};
}

}  // namespace

std::optional<std::pair<double, double>> physical_color_range(Quantity quantity,
                                                              const sph::FluidParams& fluid,
                                                              double initial_max_speed) {
  if (quantity != Quantity::density && quantity != Quantity::pressure) return std::nullopt;
  const sph::EquationOfStateModel eos(fluid);
  const double rho0 = fluid.rest_density;
  const double mach = initial_max_speed / std::sqrt(eos.sound_speed_squared(rho0));
  const double half_width = std::max(mach, 1e-3);
  const double low = rho0 * (1.0 - half_width), high = rho0 * (1.0 + half_width);
  if (quantity == Quantity::pressure) return std::pair{eos.pressure(low), eos.pressure(high)};
  return std::pair{low, high};
}

double drawn_value(const FrameInput& frame, Quantity quantity, std::size_t i) {
  const Particles& p = *frame.particles;
  switch (quantity) {
    case Quantity::density:
      return p.density[i];
    case Quantity::speed:
      return std::hypot(p.vx[i], p.vy[i]);
    case Quantity::pressure:
      return p.pressure[i];
    case Quantity::custom:
      return frame.custom_values[i];
  }
  return 0.0;
}

std::pair<double, double> first_frame_color_range(const FrameInput& frame, Quantity quantity,
                                                  bool diverging, double rest_density) {
  const Particles& p = *frame.particles;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.kind.empty() && p.kind[i] == ParticleKind::wall) continue;
    const double v = drawn_value(frame, quantity, i);
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(hi >= lo)) lo = hi = 0.0;  // no fluid particle
  return rounded_color_range(quantity, diverging, rest_density, lo, hi);
}

std::pair<double, double> rounded_color_range(Quantity quantity, bool diverging,
                                              double rest_density, double lo, double hi) {
  const double rho0 = rest_density;
  // Rounded outward to two significant digits of the span, so the bar's ends read cleanly.
  auto unit_of = [](double span) { return std::pow(10.0, std::floor(std::log10(span)) - 1.0); };
  auto down = [](double v, double unit) { return std::floor(v / unit + 1e-9) * unit; };
  auto up = [](double v, double unit) { return std::ceil(v / unit - 1e-9) * unit; };
  std::pair<double, double> range;
  if (quantity == Quantity::density && diverging) {
    double half = std::max({std::abs(hi - rho0), std::abs(lo - rho0), 1e-3 * rho0});
    half = up(half, unit_of(half));
    range = std::pair{rho0 - half, rho0 + half};
    lo = std::min(lo, rho0);  // the unrounded fallback below still holds rho0
    hi = std::max(hi, rho0);
  } else if (quantity == Quantity::speed) {
    const double top = hi > 0.0 ? hi : 1.0;
    range = std::pair{0.0, up(top, unit_of(top))};
    lo = 0.0;
    hi = top;
  } else if (hi > lo) {
    const double unit = unit_of(hi - lo);
    range = std::pair{down(lo, unit), up(hi, unit)};
  } else {
    const double half = std::max(1e-3 * std::abs(lo), 1e-12);
    range = std::pair{lo - half, lo + half};
  }
  if (finite_and_ordered(range)) return range;
  // Hostile values only: rounding overflowed or lost the span.
  return finite_and_ordered({lo, hi}) ? std::pair{lo, hi} : widened(lo);
}

}  // namespace sph::render

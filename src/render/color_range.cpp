#include "render/color_range.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/eos.hpp"
#include "sph/vorticity.hpp"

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

void set_flow_scales(RenderSettings& settings, const sph::FluidParams& fluid,
                     const sph::Domain& domain, double initial_max_speed, double wall_speed) {
  const sph::EquationOfStateModel eos(fluid);
  const double fall =
      2.0 * (std::abs(fluid.gravity_x) * domain.width + std::abs(fluid.gravity_y) * domain.height);
  const double speed = std::max({initial_max_speed, std::sqrt(fall), std::abs(wall_speed)});
  const double sound = std::sqrt(eos.sound_speed_squared(fluid.rest_density));
  settings.flow_speed = std::isfinite(speed) ? speed : 0.0;
  settings.sound_speed = std::isfinite(sound) ? sound : 0.0;
}

double compressive_fraction(const FrameInput& frame) {
  const sph::Domain domain{frame.width, frame.height, frame.periodic_x, frame.periodic_y};
  const Particles& p = *frame.particles;
  const std::vector<double> div = sph::divergence(p, domain, frame.smoothing_length);
  const std::vector<double> curl = sph::vorticity(p, domain, frame.smoothing_length);
  double sd = 0.0, sc = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(div[i]) || !std::isfinite(curl[i])) continue;
    sd += div[i] * div[i];
    sc += curl[i] * curl[i];
  }
  return sd + sc > 0.0 ? std::sqrt(sd / (sd + sc)) : 0.0;
}

std::string si_unit(Quantity quantity) {
  switch (quantity) {
    case Quantity::density:
      return "kg/m^3";
    case Quantity::speed:
      return "m/s";
    case Quantity::pressure:
      return "Pa";
    case Quantity::vorticity:
      return "1/s";
    case Quantity::dye:
    case Quantity::id:
    case Quantity::custom:
      return "";
  }
  return "";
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
    case Quantity::id:
      return static_cast<double>(p.id[i]);
    case Quantity::dye:
      return p.dye[i];
    case Quantity::vorticity:
    case Quantity::custom:
      return frame.custom_values[i];
  }
  return 0.0;
}

std::vector<double> fluid_values(const FrameInput& frame, Quantity quantity) {
  const Particles& p = *frame.particles;
  std::vector<double> values;
  values.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.kind.empty() && p.kind[i] == ParticleKind::wall) continue;
    const double v = drawn_value(frame, quantity, i);
    if (std::isfinite(v)) values.push_back(v);
  }
  return values;
}

std::pair<double, double> first_frame_color_range(const FrameInput& frame, Quantity quantity,
                                                  bool diverging, double rest_density) {
  const std::vector<double> values = fluid_values(frame, quantity);
  double lo = 0.0, hi = 0.0;  // no fluid particle
  if (!values.empty()) {
    const auto [min, max] = std::minmax_element(values.begin(), values.end());
    lo = *min;
    hi = *max;
  }
  return rounded_color_range(quantity, diverging, rest_density, lo, hi);
}

namespace {

/// The q-quantile of sorted, non-empty values (linear between neighbours).
double quantile(const std::vector<double>& sorted, double q) {
  const double s = q * static_cast<double>(sorted.size() - 1);
  const auto k = static_cast<std::size_t>(std::floor(s));
  if (k + 1 >= sorted.size()) return sorted.back();
  return sorted[k] + (s - static_cast<double>(k)) * (sorted[k + 1] - sorted[k]);
}

/// [centre - half, centre + half], half rounded up to two significant digits.
std::pair<double, double> symmetric_about(double centre, double half) {
  if (!(half > 0.0) || !std::isfinite(half)) half = std::max(1e-3 * std::abs(centre), 1e-12);
  const double unit = std::pow(10.0, std::floor(std::log10(half)) - 1.0);
  const double rounded = std::ceil(half / unit - 1e-9) * unit;
  const std::pair range{centre - rounded, centre + rounded};
  if (finite_and_ordered(range)) return range;
  const std::pair plain{centre - half, centre + half};
  return finite_and_ordered(plain) ? plain : widened(centre);
}

}  // namespace

std::pair<double, double> auto_color_range(std::vector<double> values, const AutoRangeInput& in) {
  const Quantity q = in.quantity;
  const bool robust = q != Quantity::id && q != Quantity::dye && q != Quantity::custom;
  std::sort(values.begin(), values.end());
  if (values.empty()) values.push_back(std::isfinite(in.centre) ? in.centre : 0.0);
  double lo = quantile(values, robust ? 0.01 : 0.0);
  double hi = quantile(values, robust ? 0.99 : 1.0);
  if (robust) {
    const double margin = 0.05 * (hi - lo);
    lo -= margin;
    hi += margin;
  }
  const double median = quantile(values, 0.5);
  // The flow's predicted variation (half-width), where its scales are known.
  const double mach = in.sound_speed > 0.0 ? in.flow_speed / in.sound_speed : 0.0;
  const double acoustic = std::clamp(in.compressive, 0.0, 1.0) * mach;  // rho' / rho0 of a wave
  const double density_half = in.rest_density * std::max(mach * mach, acoustic);
  double centre = in.centre;
  if (!std::isfinite(centre)) {
    centre = q == Quantity::density ? in.rest_density : q == Quantity::pressure ? median : 0.0;
  }
  double floor_half = 0.0;  // about `centre` when symmetric, about the median otherwise
  if (q == Quantity::density) floor_half = density_half;
  // Bernoulli's dynamic pressure rho0 U^2 / 2 (= c^2 rho0 M^2 / 2), or a sound wave's
  // c^2 rho' = c^2 rho0 M (p' = c^2 rho' for small rho', (S-15)).
  if (q == Quantity::pressure) {
    floor_half =
        in.sound_speed * in.sound_speed * in.rest_density * std::max(0.5 * mach * mach, acoustic);
  }
  if (q == Quantity::vorticity) floor_half = 2.0 * in.flow_speed / in.box_size;
  if (q == Quantity::speed) hi = std::max(hi, 1.1 * in.flow_speed);
  if (in.symmetric || q == Quantity::vorticity) {
    const double half = std::max({std::abs(hi - centre), std::abs(lo - centre), floor_half});
    return symmetric_about(centre, half);
  }
  const double floor_centre = q == Quantity::density ? in.rest_density : median;
  lo = std::min(lo, floor_centre - floor_half);
  hi = std::max(hi, floor_centre + floor_half);
  return rounded_color_range(q == Quantity::speed ? q : Quantity::custom, false, in.rest_density,
                             lo, hi);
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

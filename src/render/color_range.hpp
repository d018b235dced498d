#pragma once
/// \file color_range.hpp
/// The choice of a frame's colour range. `auto` (the default): robust percentiles of the
/// first frame's fluid values, widened to at least the variation the flow's scales predict
/// (density ~ rho0 M^2 with M = U / c), rounded to read cleanly and kept for the whole
/// run, so frames compare. An explicit [lo, hi] is used as it is.

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "render/renderer.hpp"
#include "sph/config.hpp"

namespace sph::render {

/// A_i, the value drawn for particle i of the frame: density, |v|, pressure, id, or the
/// frame's custom value (vorticity and custom).
double drawn_value(const FrameInput& frame, Quantity quantity, std::size_t i);

/// The range chosen from a frame's values: the finite values of its fluid particles (walls
/// are skipped) through rounded_color_range. See Renderer::range.
std::pair<double, double> first_frame_color_range(const FrameInput& frame, Quantity quantity,
                                                  bool diverging, double rest_density);

/// The colour range for fluid values in [lo, hi] (lo = hi = 0 when there are none):
/// density with a diverging map: rho0 -/+ max |rho - rho0| (at least 1e-3 rho0); speed:
/// [0, hi] (hi = 1 if all are at rest); otherwise [lo, hi] (+/- max(1e-3 |lo|, 1e-12) if
/// lo = hi). Chosen ends are rounded outward to two significant digits of the span
/// (0.00999 -> 0.010). Always finite with min < max: where rounding cannot give that (spans
/// beyond the doubles, or below their resolution at that magnitude) the ends are the
/// unrounded values, widened as for lo = hi if they coincide.
std::pair<double, double> rounded_color_range(Quantity quantity, bool diverging,
                                              double rest_density, double lo, double hi);

/// What the automatic range knows besides the first frame's values.
struct AutoRangeInput {
  Quantity quantity = Quantity::density;
  /// A range symmetric about `centre`; NaN centre: rest_density for density, the median of
  /// the values for pressure, 0 otherwise.
  bool symmetric = false;
  double centre = 0.0;
  double rest_density = 1.0;  ///< rho0 [mass/length^2]
  double flow_speed = 0.0;    ///< U, the speed the flow reaches; 0: unknown [length/time]
  double sound_speed = 0.0;   ///< c(rho0); 0: unknown [length/time]
  double box_size = 1.0;      ///< the box's shorter side [length]
  /// How compressive the first frame's velocity field is, in [0, 1]: the RMS divergence
  /// over the RMS of divergence and vorticity together (compressive_fraction). A compressive
  /// start (a sound wave) swings the density by about rho0 M, not rho0 M^2.
  double compressive = 0.0;
};

/// The automatic colour range of a run from its first frame's finite fluid values:
/// - the 1st and 99th percentiles (density, speed, pressure, vorticity; min and max for id,
///   dye and custom), widened by 5 % of their span each way, so that a linear profile (a fluid
///   started hydrostatic) is not saturated at t = 0 and a few outliers do not stretch it;
/// - widened to the flow's predicted variation where the frame shows less (a flow started
///   uniform): density rho0 max(M^2, compressive M) either side (M = U / c: Bernoulli's
///   rho0 M^2 / 2, doubled for the noise a particle method adds as it runs; an acoustic
///   start's rho0 M), pressure the dynamic pressure rho0 U^2 / 2 or an acoustic start's
///   c^2 rho0 compressive M about the median, speed up to 1.1 U, vorticity +/- 2 U / box_size;
/// - symmetric about the centre when asked (vorticity and diverging density always are);
/// - ends rounded outward as rounded_color_range does. Always finite with min < max.
std::pair<double, double> auto_color_range(std::vector<double> values, const AutoRangeInput& in);

/// Fills settings.flow_speed and sound_speed for auto_color_range: U = max(the initial
/// maximum speed, the free-fall speed sqrt(2 (|g_x| W + |g_y| H)) across the box, the
/// fastest sliding wall's |wall_speed|: a flow driven from rest), c = c(rho0).
void set_flow_scales(RenderSettings& settings, const sph::FluidParams& fluid,
                     const sph::Domain& domain, double initial_max_speed, double wall_speed = 0.0);

/// The SI unit of a quantity's values: "kg/m^3", "m/s", "Pa", "1/s"; "" for id and custom.
std::string si_unit(Quantity quantity);

/// AutoRangeInput::compressive of a frame: sqrt(sum div^2 / (sum div^2 + sum omega^2)) over
/// its fluid particles (sph::divergence, sph::vorticity); 0 for a fluid at rest.
double compressive_fraction(const FrameInput& frame);

/// The finite values A_i of the frame's fluid particles (walls skipped), in index order.
std::vector<double> fluid_values(const FrameInput& frame, Quantity quantity);

}  // namespace sph::render

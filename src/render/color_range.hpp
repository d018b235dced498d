#pragma once
/// \file color_range.hpp
/// The choice of a frame's colour range: from the physics before the run (the Mach number
/// bounds the density), else from the first frame's values, rounded to read cleanly.

#include <cstddef>
#include <optional>
#include <utility>

#include "render/renderer.hpp"
#include "sph/config.hpp"

namespace sph::render {

/// The range a run's frames use when the scene gives none, from the physics: a flow of
/// Mach number M = initial_max_speed / c(rho0) compresses the fluid by about M, so density
/// spans rho0 (1 -/+ max(M, 1e-3)) and pressure p(rho) over those densities [the quantity's
/// unit]. std::nullopt for speed (its range comes from the first frame, as for custom).
std::optional<std::pair<double, double>> physical_color_range(Quantity quantity,
                                                              const sph::FluidParams& fluid,
                                                              double initial_max_speed);

/// A_i, the value drawn for particle i of the frame: density, |v|, pressure or the frame's
/// custom value.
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

}  // namespace sph::render

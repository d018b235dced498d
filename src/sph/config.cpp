#include "config.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "particles.hpp"
#include "walls.hpp"

namespace sph {

std::string_view to_string(EquationOfState v) {
  return v == EquationOfState::isothermal ? "isothermal" : "tait";
}

std::string_view to_string(DensityMethod v) {
  return v == DensityMethod::summation ? "summation" : "continuity";
}

std::string_view to_string(Integrator v) {
  switch (v) {
    case Integrator::euler:
      return "euler";
    case Integrator::modified_euler:
      return "modified_euler";
    case Integrator::predictor_corrector:
      return "predictor_corrector";
    case Integrator::leapfrog:
      return "leapfrog";
  }
  return "unknown";
}

std::string_view to_string(Lattice v) {
  return v == Lattice::square ? "square" : "hex";
}

std::string_view to_string(InitialDensity v) {
  switch (v) {
    case InitialDensity::summation:
      return "summation";
    case InitialDensity::rest:
      return "rest";
    case InitialDensity::hydrostatic:
      return "hydrostatic";
    case InitialDensity::given:
      return "expression";
  }
  return "unknown";
}

std::string_view to_string(KernelKind v) {
  switch (v) {
    case KernelKind::cubic_spline:
      return "cubic_spline";
    case KernelKind::wendland_c2:
      return "wendland_c2";
    case KernelKind::wendland_c4:
      return "wendland_c4";
  }
  return "unknown";
}

std::string_view to_string(DensityDiffusion v) {
  switch (v) {
    case DensityDiffusion::none:
      return "none";
    case DensityDiffusion::molteni:
      return "molteni";
    case DensityDiffusion::antuono:
      return "antuono";
    case DensityDiffusion::fourtakas:
      return "fourtakas";
  }
  return "unknown";
}

std::string_view to_string(WallModel v) {
  return v == WallModel::generalised ? "generalised" : "repulsive";
}

}  // namespace sph

// ---------------------------------------------------------------------------------------------
// The core's parameter checks.

namespace sph {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

std::string shortest(double value) {
  std::array<char, 64> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

constexpr Bound positive{0.0, inf, false, false};
constexpr Bound non_negative{0.0, inf, true, false};
constexpr Bound finite{-inf, inf, false, false};

// clang-format off
constexpr std::array rules{
    FieldRule{"fluid.rest_density", positive, [](const SimulationParams& p) { return p.fluid.rest_density; }},
    FieldRule{"fluid.sound_speed", positive, [](const SimulationParams& p) { return p.fluid.sound_speed; }},
    FieldRule{"fluid.gamma", positive, [](const SimulationParams& p) { return p.fluid.gamma; }},
    FieldRule{"fluid.background_pressure", non_negative, [](const SimulationParams& p) { return p.fluid.background_pressure; }},
    FieldRule{"fluid.gravity_x", finite, [](const SimulationParams& p) { return p.fluid.gravity_x; }},
    FieldRule{"fluid.gravity_y", finite, [](const SimulationParams& p) { return p.fluid.gravity_y; }},
    FieldRule{"fluid.viscosity.alpha", non_negative, [](const SimulationParams& p) { return p.fluid.viscosity.alpha; }},
    FieldRule{"fluid.viscosity.beta", non_negative, [](const SimulationParams& p) { return p.fluid.viscosity.beta; }},
    FieldRule{"fluid.diffusion.delta", Bound{0.0, 1.0, false, true}, [](const SimulationParams& p) { return p.fluid.diffusion.delta; }},
    FieldRule{"fluid.viscosity.eta2", positive, [](const SimulationParams& p) { return p.fluid.viscosity.eta2; }},
    FieldRule{"fluid.viscosity.kinematic", non_negative, [](const SimulationParams& p) { return p.fluid.viscosity.kinematic; }},
    FieldRule{"fluid.viscosity.laminar_eta2", positive, [](const SimulationParams& p) { return p.fluid.viscosity.laminar_eta2; }},
    FieldRule{"smoothing_length", positive, [](const SimulationParams& p) { return p.smoothing_length; }},
    FieldRule{"walls.strength", positive, [](const SimulationParams& p) { return p.walls.strength; }, true},
    FieldRule{"walls.cutoff", positive, [](const SimulationParams& p) { return p.walls.cutoff; }, true},
    FieldRule{"walls.exponent_2", positive, [](const SimulationParams& p) { return p.walls.exponent_2; }, true},
    // Bounded: (W / W(dx))^n reaches ~1.7^n for two particles on top of each other, which
    // overflows for a huge n; Sun et al. (2017) and Monaghan (2000) take 4.
    FieldRule{"shifting.coefficient", non_negative, [](const SimulationParams& p) { return p.shifting.coefficient; }},
    FieldRule{"shifting.anti_clumping", non_negative, [](const SimulationParams& p) { return p.shifting.anti_clumping; }},
    FieldRule{"shifting.anti_clumping_exponent", Bound{0.0, 12.0, false, true}, [](const SimulationParams& p) { return p.shifting.anti_clumping_exponent; }},
    FieldRule{"shifting.max_shift", Bound{0.0, 0.5, false, true}, [](const SimulationParams& p) { return p.shifting.max_shift; }},
    FieldRule{"time.cfl", positive, [](const SimulationParams& p) { return p.time.cfl; }},
    FieldRule{"time.force_factor", positive, [](const SimulationParams& p) { return p.time.force_factor; }},
    FieldRule{"time.t_end", positive, [](const SimulationParams& p) { return p.time.t_end; }},
    FieldRule{"divergence.max_density_deviation", positive, [](const SimulationParams& p) { return p.divergence.max_density_deviation; }},
};
// clang-format on

[[noreturn]] void fail(std::string field, std::string reason) {
  throw ParamError(std::move(field), std::move(reason));
}

/// The rules that tie fields together.
void check_combinations(const SimulationParams& p, bool walls) {
  const FluidParams& fluid = p.fluid;
  if (fluid.eos == EquationOfState::tait && !(fluid.gamma > 1.0)) {
    // (S-16) internal energy has (gamma - 1) in a denominator; Tait's gamma is ~7.
    fail("fluid.gamma",
         "must be > 1 with the Tait equation of state, got " + shortest(fluid.gamma));
  }
  if (fluid.initial_density != InitialDensity::summation &&
      fluid.density != DensityMethod::continuity) {
    fail("fluid.initial_density",
         "only the continuity density starts from it; summation density is recomputed from "
         "the positions");
  }
  if (fluid.diffusion.active() && fluid.density != DensityMethod::continuity) {
    fail("fluid.diffusion.form",
         "needs continuity density (it is a term of the continuity equation)");
  }
  if (walls && !(p.walls.exponent_1 > p.walls.exponent_2)) {
    fail("walls.exponent_1", "must be > the second exponent " + shortest(p.walls.exponent_2) +
                                 ", got " + shortest(p.walls.exponent_1));
  }
  // The wall sweep reuses the fluid grid's stencils, which reach the kernel support.
  if (walls && p.walls.cutoff > 2.0 * p.smoothing_length) {
    fail("walls.cutoff", "must lie in (0, 2h] = (0, " + shortest(2.0 * p.smoothing_length) +
                             "], got " + shortest(p.walls.cutoff));
  }
  if (walls && p.walls.generalised()) {
    // The layers must cover the support of a fluid particle on the wall's face.
    if (!(p.walls.thickness >= 2.0 * p.smoothing_length * (1.0 - 1e-9))) {
      fail("walls.thickness",
           "must be >= the kernel support 2h = " + shortest(2.0 * p.smoothing_length) + ", got " +
               shortest(p.walls.thickness));
    }
    for (const double speed : p.walls.side_speed) {
      if (!std::isfinite(speed)) fail("walls.side_speed", "must be finite");
    }
  }
  {
    const TimeStepBound bound = time_step_bound(p, walls && !p.walls.generalised());
    const double steps = p.time.t_end / bound.dt;
    if (!(steps <= kMaxSteps)) {
      auto approx = [](double v) {  // 3 significant digits: a message, not a value to reuse
        std::array<char, 32> text{};
        std::snprintf(text.data(), text.size(), "%.3g", v);
        return std::string(text.data());
      };
      fail(std::string(bound.field),
           "makes the time step " + approx(bound.dt) + ", " + approx(steps) +
               " steps to time.t_end = " + shortest(p.time.t_end) + ": more than " +
               approx(kMaxSteps) + ", a run that would not end");
    }
  }
  if (p.time.adaptive) {
    // The force criterion dt <= force_factor sqrt(h / |a|) (S-25) can only lower the step;
    // its size is known only once the forces are. At the pressure's acceleration scale
    // c^2 / h (where the Courant step cfl h / c is set) it is force_factor h / c: a factor
    // that takes that step past kMaxSteps to t_end makes a run that would not end
    // (force_factor = 1e-300 did).
    const double dt = p.time.force_factor * p.smoothing_length / p.fluid.sound_speed;
    const double steps = p.time.t_end / dt;
    if (!(steps <= kMaxSteps)) {
      std::array<char, 96> text{};
      std::snprintf(text.data(), text.size(), "%.3g, %.3g steps to time.t_end = ", dt, steps);
      fail("time.force_factor",
           "makes the force criterion's time step force_factor h / c (at the acceleration c^2 / "
           "h) " +
               std::string(text.data()) + shortest(p.time.t_end) +
               ": more than 1e+12, a run that would not end");
    }
  }
  if (p.shifting.active()) {
    // The shift moves particles down the concentration gradient. At a repulsive wall or a
    // free surface (where the concentration drops) it would push particles out, so it is
    // refused there; generalised walls enter its sums and keep the concentration even
    // (ParticleShifter::apply; the scene layer refuses a free surface beside them).
    // With continuity density the shift moves the position only and each particle keeps its
    // integrated density, as DualSPHysics's shifting does (its Verlet and symplectic steps
    // add the shift to the displacement alone); docs/NUMERICS.md "Particle shifting".
    if (walls && !p.walls.generalised()) {
      fail("shifting.coefficient",
           "is for wall-free (periodic) fluid or generalised walls only: at a repulsive "
           "wall the concentration gradient would push particles out");
    }
  }
}

}  // namespace

TimeStepBound time_step_bound(const SimulationParams& p, bool repulsive_walls) {
  // (S-25) Courant: dt = C h / c.
  TimeStepBound bound{p.time.cfl * p.smoothing_length / p.fluid.sound_speed, "fluid.sound_speed"};
  if (p.fluid.viscosity.laminar()) {
    // Morris, Fox & Zhu (1997): the explicit viscous term is stable for dt <= 0.125 h^2 / nu.
    const double h = p.smoothing_length;
    const double viscous = 0.125 * h * h / p.fluid.viscosity.kinematic;
    if (viscous < bound.dt) bound = {viscous, "fluid.viscosity.kinematic"};
  }
  if (repulsive_walls) {
    // The wall's own Courant bound: a fluid particle in one wall particle's field
    // oscillates about r0 with omega^2 = phi''(r0) = (p1 - p2) D / r0^2 (WallForceLaw);
    // dt <= C / omega keeps 2 pi / C steps per period (25 at C = 0.25).
    const double wall = p.time.cfl / std::sqrt(WallForceLaw::stiffness_at_cutoff(p.walls));
    if (wall < bound.dt) bound = {wall, "walls.strength"};
  }
  return bound;
}

ParamError::ParamError(std::string field, std::string reason)
    : std::invalid_argument(field.empty() ? reason : field + ": " + reason),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

bool Bound::contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool above = low_closed ? value >= low : value > low;
  const bool below = high_closed ? value <= high : value < high;
  return above && below;
}

std::string Bound::text() const {
  const bool open_low = std::isinf(low), open_high = std::isinf(high);
  if (open_low && open_high) return "finite";
  // Appending, not char* + string: GCC 12 warns falsely (-Wrestrict) on that.
  std::string text;
  if (open_high) return text.append(low_closed ? ">= " : "> ").append(shortest(low));
  if (open_low) return text.append(high_closed ? "<= " : "< ").append(shortest(high));
  return text.append(low_closed ? "[" : "(")
      .append(shortest(low))
      .append(", ")
      .append(shortest(high))
      .append(high_closed ? "]" : ")");
}

std::string Bound::requirement() const {
  return std::string(std::isinf(low) || std::isinf(high) ? "must be " : "must lie in ")
      .append(text());
}

std::span<const FieldRule> field_rules() {
  return rules;
}

const FieldRule& field_rule(std::string_view field) {
  for (const FieldRule& rule : rules) {
    if (rule.field == field) return rule;
  }
  throw std::logic_error("no rule for the field " + std::string(field));
}

void check_fields(const SimulationParams& p, bool walls) {
  if (p.threads < 0) fail("threads", "must be >= 0 (0 = the OpenMP default)");
  if (p.min_particles_per_thread < 1) fail("min_particles_per_thread", "must be >= 1");
  for (const FieldRule& rule : rules) {
    if (rule.walls_only && !walls) continue;
    const double value = rule.value(p);
    if (!rule.bound.contains(value)) {
      fail(std::string(rule.field), rule.bound.requirement() + ", got " + shortest(value));
    }
  }
  check_combinations(p, walls);
}

void check_params(const SimulationParams& p, const Particles& particles) {
  const bool walls = std::any_of(particles.kind.begin(), particles.kind.end(),
                                 [](ParticleKind k) { return k == ParticleKind::wall; });
  check_fields(p, walls);
  if (walls && std::none_of(particles.kind.begin(), particles.kind.end(),
                            [](ParticleKind k) { return k == ParticleKind::fluid; })) {
    fail("", "no fluid particles, only walls");
  }
  // Along a closed axis nothing wraps: every particle must start inside the box, but for
  // the particles of generalised walls, which lie outside it by at most their thickness.
  for (std::size_t i = 0; i < particles.x.size() && i < particles.y.size(); ++i) {
    const bool outer_wall = p.walls.generalised() && i < particles.kind.size() &&
                            particles.kind[i] == ParticleKind::wall;
    const double margin = outer_wall ? p.walls.thickness : 0.0;
    auto inside = [&](double v, double length) { return v >= -margin && v <= length + margin; };
    if ((!p.domain.periodic_x && !inside(particles.x[i], p.domain.width)) ||
        (!p.domain.periodic_y && !inside(particles.y[i], p.domain.height))) {
      fail("", outer_wall ? "a wall particle lies outside the box by more than walls.thickness"
                          : "a particle lies outside the box along a closed axis");
    }
  }
  if (particles.size() == 0) fail("", "no particles");
  if (particles.size() >= std::numeric_limits<std::uint32_t>::max()) fail("", "too many particles");
}

}  // namespace sph

#pragma once
/// \file config.hpp
/// Plain configuration structs of the SPH core, with defaults and units.
/// The scene parser fills these; the core reads them. Nothing here knows of files or TOML.
///
/// Units: the core is unit-agnostic but consistent; the shipped scenes use a unit box
/// (length L), unit speed U and unit rest density. "density" is a 2-D (areal) density.

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "spline_pieces.hpp"

namespace sph {

struct Particles;
struct SimulationParams;

/// Equation of state, METHOD.md "Equation of state".
enum class EquationOfState {
  isothermal,  ///< (S-15) p = c^2 rho / gamma
  tait,        ///< (S-16) p = p0 [ (rho/rho0)^gamma - 1 ], p0 = rho0 c^2 / gamma
};

/// How density is obtained.
enum class DensityMethod {
  summation,   ///< (S-11) rho_i = sum_j m_j W_ij, recomputed at every force evaluation
  continuity,  ///< (S-3) d rho_i/dt = sum_j m_j v_ij . grad_i W_ij, integrated in time
};

/// Time integrator, METHOD.md "Time integration".
enum class Integrator {
  euler,                ///< (S-23a,b), first order, one force evaluation per step
  modified_euler,       ///< (S-23c,d), one force evaluation per step
  predictor_corrector,  ///< (S-24a-f), two force evaluations per step
  leapfrog,             ///< kick-drift-kick (velocity Verlet), one force evaluation per step
};

/// Initial lattice.
enum class Lattice { square, hex };

/// The box [0, width) x [0, height), periodic or closed per axis. Along a periodic axis
/// distances are minimum images and particles wrap; along a non-periodic axis there is no
/// wrap, walls (WallParams) must keep the fluid inside [0, width], and a fluid particle that
/// leaves it ends the run as diverged.
struct Domain {
  double width = 1.0;      ///< box size along x [length]
  double height = 1.0;     ///< box size along y [length]
  bool periodic_x = true;  ///< minimum image along x; false: closed along x (walls)
  bool periodic_y = true;  ///< minimum image along y; false: closed along y (walls)
};

/// The viscous terms of the momentum equation, each off unless set:
/// - Monaghan (1992) artificial viscosity, (S-20, S-21); alpha = beta = 0 switches it off;
/// - laminar (physical) viscosity of kinematic viscosity nu, Morris, Fox & Zhu (1997)
///   eq. 8 in the form of METHOD-NEXT.md "Laminar viscosity" with mu = rho nu:
///       (dv_i/dt)_visc = sum_j m_j (mu_i + mu_j) (r_ij . grad_i W_ij)
///                        / (rho_i rho_j (r^2 + eta_l^2 h^2)) v_ij,
///   Morris et al.'s guard eta_l^2 = 0.01 by default,
///   pairwise antisymmetric (momentum exact), its power counted as dissipated energy.
///   nu = 0 switches it off. It acts between fluid particles only: the (S-22) walls do not
///   feel it (a free-slip wall).
struct ViscosityParams {
  double alpha = 0.0;      ///< linear (bulk) coefficient [-]
  double beta = 0.0;       ///< quadratic (von Neumann-Richtmyer) coefficient [-]
  double eta2 = 0.01;      ///< eta^2, singularity guard in mu_ij, in units of h^2 [-]
  double kinematic = 0.0;  ///< nu of the laminar term [length^2/time]; 0 = off
  /// eta_l^2, the laminar term's singularity guard, in units of h^2 [-]. It lowers the
  /// viscosity a pair at distance r feels by r^2 / (r^2 + eta_l^2 h^2): in the continuum, by
  /// 1.6 % for Wendland C2 with 0.01 (0.17 % with 0.001), whatever h/dx.
  double laminar_eta2 = 0.01;
  /// Whether the artificial viscosity (S-20, S-21) acts.
  bool artificial() const { return alpha != 0.0 || beta != 0.0; }
  /// Whether the laminar viscosity (Morris et al. 1997) acts.
  bool laminar() const { return kinematic != 0.0; }
  /// Whether either acts.
  bool active() const { return artificial() || laminar(); }
};

/// The initial density of the continuity method (S-3); summation density (S-11) is
/// recomputed from the positions and ignores it.
enum class InitialDensity {
  summation,    ///< (S-11) of the initial particles (deficient near a free surface)
  rest,         ///< rho0 everywhere
  hydrostatic,  ///< p(rho) - p(rho0) = rho0 |g| d, d the depth below the highest fluid particle
                ///< (with generalised walls: below the surface dx/2 above it)
  given,        ///< the fluid particles' own densities, as passed in (a scene's initial.density)
};

/// Density diffusion in the continuity equation (delta-SPH), docs/NUMERICS.md "Density
/// diffusion": d rho_i/dt gains D_i = delta h c sum_j psi_ij . grad_i W_ij m_j / rho_j with
///   molteni:   psi_ij = 2 (rho_j - rho_i) (r_j - r_i) / r^2     (Molteni & Colagrossi 2009)
///   antuono:   that less (<grad rho>^L_i + <grad rho>^L_j), the renormalised density
///              gradients, so a linear density field is left alone (Antuono et al. 2010)
///   fourtakas: rho_j - rho_i less its hydrostatic part rho0 g . (r_j - r_i) / c_s^2
///              (Fourtakas et al. 2019), so a hydrostatic column is left alone.
/// The pair terms are antisymmetric: mass is exactly conserved. Only with continuity density.
enum class DensityDiffusion { none, molteni, antuono, fourtakas };
struct DiffusionParams {
  DensityDiffusion form = DensityDiffusion::none;  ///< off by default
  double delta = 0.1;                              ///< delta [-] (0.1 is usual)
  bool active() const { return form != DensityDiffusion::none; }
};

struct FluidParams {
  double rest_density = 1.0;                          ///< rho0 [mass/length^2]
  EquationOfState eos = EquationOfState::isothermal;  ///< (S-15) or (S-16)
  double sound_speed = 10.0;                          ///< c (S-15) or c0 (S-16) [length/time]
  double gamma = 1.0;                                 ///< exponent gamma of (S-15)/(S-16) [-]
  ViscosityParams viscosity;                          ///< off by default
  DensityMethod density = DensityMethod::summation;   ///< (S-11) by default
  /// Background pressure pb subtracted from p in the momentum equation only
  /// [mass/time^2]; 0 = off. A constant pressure has no gradient in the continuum, but the
  /// symmetric SPH term turns it into a lattice stiffness (S-15's pb = c^2 rho0 / gamma
  /// makes a resting square lattice unstable at h/dx = 1.3 and shifts the sound speed by
  /// an h/dx-dependent amount). With pb set, u(rho) gains pb (1/rho - 1/rho0) so that
  /// du/drho = (p - pb)/rho^2 and the total energy stays conserved.
  double background_pressure = 0.0;
  /// Body force per unit mass g, the "+ g" of the momentum equation (METHOD.md "Momentum")
  /// [length/time^2]; zero = off. Along a closed axis its potential -m g . r is part of the
  /// total energy; along a periodic one (a channel driven by a pressure gradient, as in
  /// Morris et al. 1997's Poiseuille flow) it has none, and its power sum m g . v is
  /// counted, with the opposite sign, in the dissipated energy instead.
  double gravity_x = 0.0;
  double gravity_y = 0.0;
  InitialDensity initial_density = InitialDensity::summation;  ///< continuity density only
  DiffusionParams diffusion;  ///< continuity density only; off by default
  bool has_gravity() const { return gravity_x != 0.0 || gravity_y != 0.0; }
};

/// How wall particles act on the fluid.
///  - repulsive: the force (S-22) of Monaghan (1994) below (WallForceLaw), one row of
///    particles on the box's edges or on segments and outlines inside it;
///  - generalised: the wall of Adami, Hu & Adams (2012), METHOD-NEXT.md "Generalised wall
///    boundary": layers of wall particles just outside the box's closed edges, as deep as the
///    kernel support, continuing the fluid's square lattice; each evaluation gives every
///    wall particle w the pressure extrapolated from the fluid particles f around it (Adami
///    et al. 2012 eq. 27, Shepard-weighted, with the body force),
///        p_w = [sum_f p_f W_wf + g . sum_f rho_f (r_w - r_f) W_wf] / sum_f W_wf,
///    its density from p_w by the inverse of the equation of state, and, at a no-slip wall,
///    the velocity 2 v_wall - sum_f v_f W_wf / sum_f W_wf (eq. 22-23) in the viscous terms.
///    The fluid then feels the walls through its ordinary sums: the wall mass joins the
///    density, the pressure term of the momentum equation, the continuity rate (with the
///    wall's own velocity) and, at no-slip walls, the viscous terms; at free-slip walls
///    there is no viscous interaction (Adami et al. 2012, section 2.3).
enum class WallModel { repulsive, generalised };

/// The box's edges, in the order of the per-side arrays of WallParams.
enum class WallSide : std::uint8_t { left = 0, right = 1, bottom = 2, top = 3 };

/// The fluid's parameters with g only along the closed axes of `domain`: the part of g that
/// has a potential and weighs on a column (along a periodic axis g drives a flow instead:
/// FluidParams::gravity_x). Used for the gravity energy, the hydrostatic initial density and
/// Fourtakas et al.'s hydrostatic density difference.
inline FluidParams with_closed_axis_gravity(FluidParams fluid, const Domain& domain) {
  if (domain.periodic_x) fluid.gravity_x = 0.0;
  if (domain.periodic_y) fluid.gravity_y = 0.0;
  return fluid;
}

/// Wall particles (ParticleKind::wall) and their repulsive force, (S-22) in the form of
/// Monaghan (1994): a wall particle at distance r < r0 pushes a fluid particle with
///     a = D [ (r0/r)^p1 - (r0/r)^p2 ] r_vec / r^2     (force per unit mass, r_vec from the
/// wall particle to the fluid particle), zero beyond r0; its potential is
///     phi(r) = D [ (r0/r)^p1 / p1 - (r0/r)^p2 / p2 - (1/p1 - 1/p2) ],  phi(r0) = 0.
/// Wall particles never move. The scene fills the defaults (docs/SCENES.md).
struct WallParams {
  double strength = 0.0;     ///< D [length^2/time^2], of the order of the largest speed squared
  double cutoff = 0.0;       ///< r0 [length], <= the kernel support 2h
  double exponent_1 = 12.0;  ///< p1 [-] (Monaghan 1994: 12)
  double exponent_2 = 4.0;   ///< p2 [-] (Monaghan 1994: 4), 0 < p2 < p1
  /// Wall particles also join the fluid's density (summation, or the continuity rate) with
  /// their mass, and so the pressure term (METHOD.md "Momentum" with p_j/rho_j^2 = 0).
  bool in_density = false;
  WallModel model = WallModel::repulsive;  ///< repulsive (S-22) or generalised (Adami 2012)
  /// Generalised walls: how far their particles reach outside the box's closed edges
  /// [length] (a particle farther out is refused), at least the kernel support 2h.
  double thickness = 0.0;
  /// Generalised walls: the tangential velocity of each side [length/time], along +y for
  /// left and right, along +x for bottom and top (a sliding lid; the particles stay in
  /// place). A wall particle belongs to the side it lies beyond (bottom or top in the
  /// corners: wall_side()).
  std::array<double, 4> side_speed{};
  /// Generalised walls: no-slip (true) or free-slip (false) per side, in WallSide order.
  std::array<bool, 4> no_slip{true, true, true, true};
  bool generalised() const { return model == WallModel::generalised; }
};

/// Where wall particles are laid (the scene's [walls] group); see walls.hpp.
struct WallSegment {
  double x0, y0, x1, y1;  ///< end points [length]
};
struct WallLayout {
  double spacing = 0.0;               ///< distance between neighbouring wall particles [length]
  bool left = false;                  ///< a wall along x = 0 (needs periodic_x = false); likewise:
  bool right = false;                 ///< x = width
  bool bottom = false;                ///< y = 0 (needs periodic_y = false)
  bool top = false;                   ///< y = height
  std::vector<WallSegment> segments;  ///< straight walls, particles from end to end
};

/// How the initial particles are laid out (the fill region and velocities are callables,
/// see lattice.hpp).
struct LatticeParams {
  Lattice lattice = Lattice::square;  ///< square or hexagonal
  double spacing = 0.02;   ///< nominal particle spacing dx [length]; adjusted to tile the box
  double h_over_dx = 1.3;  ///< smoothing length h = h_over_dx * dx [-]
  double jitter = 0.0;     ///< uniform random displacement, fraction of dx [-], in [0, 0.5)
  std::uint64_t seed = 1;  ///< seed of the jitter's random numbers
};

struct TimeParams {
  Integrator integrator = Integrator::leapfrog;
  double cfl = 0.25;           ///< Courant number C in dt = C h / c (S-25) [-]
  bool adaptive = false;       ///< also apply the force criterion (S-25) every step
  double force_factor = 0.25;  ///< the 0.25 of dt <= 0.25 min sqrt(h/|a|) (S-25) [-]
  double t_end = 1.0;          ///< simulated time to reach [time]
};

/// What stops a run as diverged (besides non-finite values).
struct DivergenceParams {
  /// A density outside rho0 * [1 - d, 1 + d] with d = max_density_deviation ends the run.
  double max_density_deviation = 0.5;
};

/// Particle shifting (shifting.hpp, docs/NUMERICS.md "Particle shifting"): after each step's
/// position update every fluid particle moves by
///     dr_i = -A h U dt sum_j V_j [1 + R (W_ij / W(dx_i))^n] grad_i W_ij,   |dr_i| <= max_shift h,
/// U = max_i |v_i|, V_j = m_j / rho_j, dx_i = sqrt(m_i / rho0) (Sun et al. 2017 eq. 7 with
/// A = 4), and its velocity gains (dr_i . grad) v_i (Lind et al. 2012). coefficient = 0 is
/// off. Not conservative: total energy and momentum drift at the truncation-error level.
struct ShiftingParams {
  double coefficient = 0.0;           ///< A [-]; 0 = off (Sun et al. 2017: 4)
  double anti_clumping = 0.2;         ///< R [-] (Sun et al. 2017: 0.2)
  double anti_clumping_exponent = 4;  ///< n [-], in (0, 12] (Sun et al. 2017: 4)
  double max_shift = 0.1;             ///< cap on |dr_i|, in units of h [-]
  bool correct_velocity = true;       ///< add (dr_i . grad) v_i to v_i
  bool active() const { return coefficient > 0.0; }
};

/// Everything the core needs to advance a state.
struct SimulationParams {
  Domain domain;
  FluidParams fluid;
  TimeParams time;
  DivergenceParams divergence;
  WallParams walls;         ///< used when the particles include walls
  ShiftingParams shifting;  ///< off by default
  /// The kernel of the density and force sweeps and the lattice mass (the shift keeps the
  /// cubic spline: it only regularises the arrangement).
  KernelKind kernel = KernelKind::cubic_spline;
  double smoothing_length = 0.026;  ///< h [length]; set from LatticeParams by the lattice builder
  int threads = 0;                  ///< OpenMP threads; 0 = the OpenMP default
  /// A run uses at most one thread per this many particles (and at least one). Each
  /// parallel loop costs a fork and a barrier: microseconds on a quiet machine, but up to a
  /// scheduler time slice when other processes hold the cores, which made 200-particle runs
  /// 50x slower on two threads than on one. Results are bit-identical for any thread count,
  /// so this changes only speed.
  int min_particles_per_thread = 1024;
};

/// A parameter the core refuses: which field of SimulationParams ("fluid.sound_speed", the
/// path of its members) and why ("must be > 0, got -1"). It names no scene key: the scene
/// layer maps the field to the key that fills it.
class ParamError : public std::invalid_argument {
 public:
  ParamError(std::string field, std::string reason);
  /// Dotted member path in SimulationParams; empty for a fault of the particles.
  const std::string& field() const { return field_; }
  /// What is wrong, without the field ("must be > 0, got -1").
  const std::string& reason() const { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

/// An interval of allowed values; an infinite end means no bound on that side (the value must
/// still be finite).
struct Bound {
  double low;
  double high;
  bool low_closed;
  bool high_closed;
  bool contains(double value) const;
  /// "> 0", ">= 0", "(0, 3]", "[0, 0.5)", "finite".
  std::string text() const;
  /// "must be > 0", "must lie in (0, 3]", "must be finite".
  std::string requirement() const;
};

/// The range of one numeric field of SimulationParams, declared once: check_params tests
/// it, the scene layer applies it to the key that fills the field and documents it.
struct FieldRule {
  std::string_view field;                      ///< member path, "fluid.sound_speed"
  Bound bound;                                 ///< allowed values
  double (*value)(const SimulationParams& p);  ///< the field's value
  bool walls_only = false;                     ///< checked only when the particles include walls
};

/// Every FieldRule, in the order check_params tests them.
std::span<const FieldRule> field_rules();

/// The rule of `field`; throws std::logic_error for a field without one.
const FieldRule& field_rule(std::string_view field);

/// The largest time step the parameters allow before a run's forces are known, and the field
/// whose bound it is: (S-25)'s Courant step cfl h / c ("fluid.sound_speed"), the laminar
/// viscosity's 0.125 h^2 / nu (Morris, Fox & Zhu 1997; "fluid.viscosity.kinematic") and,
/// with `repulsive_walls`, the (S-22) walls' cfl / omega ("walls.strength"), the smallest of
/// those that apply. The runtime force bound (time.force_factor) can only lower it.
struct TimeStepBound {
  double dt;
  std::string_view field;
};
TimeStepBound time_step_bound(const SimulationParams& p, bool repulsive_walls);

/// The most steps to time.t_end at time_step_bound() that check_fields accepts: a run that
/// needs more would not end (a trillion steps; and 1e12 keeps dt above t_end's rounding).
inline constexpr double kMaxSteps = 1e12;

/// The checks of the parameters alone: every FieldRule, then the rules that tie fields
/// together (the Tait gamma, the wall exponents and cutoff, shifting and the density method,
/// at most kMaxSteps to t_end). `walls`: the particles include wall particles.
/// \throws ParamError naming the first field that fails
void check_fields(const SimulationParams& p, bool walls);

/// check_fields and the particles against the parameters (some fluid, inside a closed box,
/// at most 2^32 - 2 of them). The Simulation constructor calls it.
/// \throws ParamError (field empty for a fault of the particles)
void check_params(const SimulationParams& p, const Particles& particles);

std::string_view to_string(EquationOfState v);
std::string_view to_string(DensityMethod v);
std::string_view to_string(Integrator v);
std::string_view to_string(Lattice v);
std::string_view to_string(InitialDensity v);
std::string_view to_string(KernelKind v);
std::string_view to_string(DensityDiffusion v);
std::string_view to_string(WallModel v);

}  // namespace sph

#pragma once
/// \file particles.hpp
/// The particle state as one struct of arrays, double precision, and the one description of
/// its per-particle arrays (kParticleFields) that reordering, state checks, checkpoints,
/// particle dumps and VTK files all visit: a new per-particle array is one line there.

#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <vector>

namespace sph {

/// Particle kinds: fluid, and the fixed wall particles (S-22) that share the fluid's arrays
/// and neighbour grid (walls.hpp), stored after the fluid.
enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1 };

/// Struct of arrays. Index i is the position in memory, which changes when the arrays are
/// re-sorted by cell; `id` is the particle's permanent number (its index at creation).
/// Every array is listed in kParticleFields below.
struct Particles {
  std::vector<double> x, y;          ///< position [length], inside [0, width) x [0, height)
  std::vector<double> vx, vy;        ///< velocity [length/time]
  std::vector<double> ax, ay;        ///< acceleration of the last force evaluation [length/time^2]
  std::vector<double> mass;          ///< m_i [mass]
  std::vector<double> density;       ///< rho_i [mass/length^2]
  std::vector<double> pressure;      ///< p_i from the EOS [mass/time^2]
  std::vector<double> density_rate;  ///< d rho_i / dt of the last evaluation (S-3)
  std::vector<std::uint32_t> id;     ///< permanent particle number
  std::vector<ParticleKind> kind;    ///< fluid or wall
  std::vector<double> dye;           ///< a passive marker set at t = 0 and carried along [-]

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  /// Reorder every array so that new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
  /// The same for the first order.size() entries only (order a permutation of [0,
  /// order.size())); later entries (the walls) stay. Uses `scratch` and allocates nothing
  /// once the scratch buffers have grown to size(); copies on `threads` threads.
  struct Scratch;
  void permute_prefix(const std::vector<std::uint32_t>& order, Scratch& scratch, int threads);
  /// permute_prefix() of the arrays a force evaluation does not recompute
  /// (FieldEvaluation::keeps: positions, velocities, mass, kind, id, dye), and of the density
  /// when `density_is_state` (continuity density). The others (accelerations, pressure,
  /// density rate, and a summation density) keep their old order until the evaluation
  /// that follows overwrites them.
  void permute_state_prefix(const std::vector<std::uint32_t>& order, Scratch& scratch, int threads,
                            bool density_is_state);
};

/// Reusable buffers for Particles::permute_prefix and permute_prefix(), one per element type.
struct Particles::Scratch {
  std::vector<double> real;
  std::vector<std::uint32_t> index;
  std::vector<ParticleKind> kind;

  template <class T>
  std::vector<T>& buffer() {
    if constexpr (std::is_same_v<T, double>) {
      return real;
    } else if constexpr (std::is_same_v<T, std::uint32_t>) {
      return index;
    } else {
      static_assert(std::is_same_v<T, ParticleKind>);
      return kind;
    }
  }
};

/// What a force evaluation does with an array.
enum class FieldEvaluation : std::uint8_t {
  keeps,       ///< step-to-step state: never recomputed (positions, velocities, ...)
  overwrites,  ///< recomputed by every evaluation (its history is the last evaluation's)
  overwrites_with_summation,  ///< recomputed with summation density, state with continuity
};

/// How a VTK file (io/vtk.hpp) shows an array.
enum class VtkShown : std::uint8_t {
  no,
  scalar,    ///< a point-data array of its own, named after the field
  vector_x,  ///< the x component of the point-data vector `vtk_name` (y in the next field)
  vector_y,
  point_x,  ///< the x coordinate of the points (y in the next field)
  point_y,
};

/// One per-particle array: its name (checkpoints, dump columns, VTK arrays), its member,
/// its unit, what a force evaluation does with it, and which outputs show it.
template <class T>
struct ParticleField {
  using Element = T;
  const char* name;
  std::vector<T> Particles::*member;
  const char* unit;
  FieldEvaluation evaluation;
  bool dumped;  ///< a column of the particle dumps (io/particle_dump.hpp)
  VtkShown vtk;
  const char* vtk_name;  ///< the VTK array of a vector component or point coordinate
};

/// Every per-particle array, in the one order that checkpoints store them, particle dumps
/// write their columns (the `dumped` ones: x,y,vx,vy,density,pressure) and VTK files their
/// point data (velocity, density, pressure, kind, id; then the points). The dye (0 unless
/// the scene sets output.dye) is checkpointed but neither dumped nor in the VTK files, so
/// those stay as they were.
inline constexpr std::tuple kParticleFields{
    // clang-format off
    ParticleField<double>{"x", &Particles::x, "length", FieldEvaluation::keeps, true, VtkShown::point_x, "position"},
    ParticleField<double>{"y", &Particles::y, "length", FieldEvaluation::keeps, true, VtkShown::point_y, "position"},
    ParticleField<double>{"vx", &Particles::vx, "length/time", FieldEvaluation::keeps, true, VtkShown::vector_x, "velocity"},
    ParticleField<double>{"vy", &Particles::vy, "length/time", FieldEvaluation::keeps, true, VtkShown::vector_y, "velocity"},
    ParticleField<double>{"ax", &Particles::ax, "length/time^2", FieldEvaluation::overwrites, false, VtkShown::no, ""},
    ParticleField<double>{"ay", &Particles::ay, "length/time^2", FieldEvaluation::overwrites, false, VtkShown::no, ""},
    ParticleField<double>{"mass", &Particles::mass, "mass", FieldEvaluation::keeps, false, VtkShown::no, ""},
    ParticleField<double>{"density", &Particles::density, "mass/length^2", FieldEvaluation::overwrites_with_summation, true, VtkShown::scalar, "density"},
    ParticleField<double>{"pressure", &Particles::pressure, "mass/time^2", FieldEvaluation::overwrites, true, VtkShown::scalar, "pressure"},
    ParticleField<double>{"density_rate", &Particles::density_rate, "mass/length^2/time", FieldEvaluation::overwrites, false, VtkShown::no, ""},
    ParticleField<ParticleKind>{"kind", &Particles::kind, "", FieldEvaluation::keeps, false, VtkShown::scalar, "kind"},
    ParticleField<std::uint32_t>{"id", &Particles::id, "", FieldEvaluation::keeps, false, VtkShown::scalar, "id"},
    ParticleField<double>{"dye", &Particles::dye, "-", FieldEvaluation::keeps, false, VtkShown::no, ""},
    // clang-format on
};

/// Calls f(field) for every entry of kParticleFields, in order.
template <class F>
constexpr void for_each_particle_field(F&& f) {
  std::apply([&](const auto&... field) { (f(field), ...); }, kParticleFields);
}

/// Entries [0, order.size()) of `values` become values[order[k]]; later entries stay.
/// `values` swaps buffers with `scratch` (so the arrays keep their capacity between calls).
/// An array shorter than `order` (one not in use) is left alone.
template <class T>
void permute_prefix(std::vector<T>& values, const std::vector<std::uint32_t>& order,
                    std::vector<T>& scratch, int threads);

}  // namespace sph

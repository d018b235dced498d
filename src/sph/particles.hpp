#pragma once
/// \file particles.hpp
/// The particle state as one struct of arrays, double precision.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sph {

/// Particle kinds. Only fluid particles exist today; the wall kind (S-22) is reserved so
/// that fixed boundary particles can join the same arrays and the same neighbour grid.
enum class ParticleKind : std::uint8_t { fluid = 0, wall = 1 };

/// Struct of arrays. Index i is the position in memory, which changes when the arrays are
/// re-sorted by cell; `id` is the particle's permanent number (its index at creation).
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

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  /// Reorder every array so that new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
  /// The same for the first order.size() entries only (order a permutation of [0,
  /// order.size())); later entries (the walls) stay. Uses `scratch` and allocates nothing
  /// once the scratch buffers have grown to size(); copies on `threads` threads.
  struct Scratch;
  void permute_prefix(const std::vector<std::uint32_t>& order, Scratch& scratch, int threads);
  /// permute_prefix() of the arrays a force evaluation does not recompute: positions,
  /// velocities, mass, id, kind, and the density when `density_is_state` (continuity
  /// density). The others (accelerations, pressure, density rate, and a summation
  /// density) keep their old order until the evaluation that follows overwrites them.
  void permute_state_prefix(const std::vector<std::uint32_t>& order, Scratch& scratch, int threads,
                            bool density_is_state);
};

/// Reusable buffers for Particles::permute_prefix and permute_prefix().
struct Particles::Scratch {
  std::vector<double> real;
  std::vector<std::uint32_t> index;
  std::vector<ParticleKind> kind;
};

/// Entries [0, order.size()) of `values` become values[order[k]]; later entries stay.
/// `values` swaps buffers with `scratch` (so the arrays keep their capacity between calls).
/// An array shorter than `order` (one not in use) is left alone.
template <class T>
void permute_prefix(std::vector<T>& values, const std::vector<std::uint32_t>& order,
                    std::vector<T>& scratch, int threads);

}  // namespace sph

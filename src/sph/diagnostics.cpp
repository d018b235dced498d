#include "diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "eos.hpp"
#include "parallel.hpp"

namespace sph {

namespace {

/// The sums over one block of particles.
struct Partial {
  double kinetic = 0.0, internal = 0.0, px = 0.0, py = 0.0, density_sum = 0.0, gravity = 0.0;
  double density_min = std::numeric_limits<double>::infinity();
  double density_max = -std::numeric_limits<double>::infinity();
  double max_speed2 = 0.0;
  std::size_t fluid_count = 0;
};

/// Particles per block: the blocks, not the threads, fix the order of the additions.
constexpr std::size_t kBlock = 4096;

}  // namespace

void measure(const Particles& particles, const FluidParams& fluid, Diagnostics& out, int threads) {
  const EquationOfStateModel eos(fluid);
  const bool has_gravity = fluid.has_gravity();
  const std::size_t n = particles.size();
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<Partial> partial(blocks);
  const auto block_count = static_cast<std::int64_t>(blocks);
  // Each block summed in memory order, the blocks' sums then added in block order: the
  // same additions in the same order for any number of threads.
  parallel_for(block_count, thread_count(threads), 1, [&](std::int64_t b) {
    Partial s;
    const std::size_t first = static_cast<std::size_t>(b) * kBlock;
    const std::size_t last = std::min(n, first + kBlock);
    for (std::size_t i = first; i < last; ++i) {
      if (particles.kind[i] != ParticleKind::fluid) continue;
      const double m = particles.mass[i], vx = particles.vx[i], vy = particles.vy[i];
      const double rho = particles.density[i];
      const double speed2 = vx * vx + vy * vy;
      s.kinetic += 0.5 * m * speed2;
      s.internal += m * eos.internal_energy(rho);  // METHOD.md "Energy": E = sum m (v^2/2 + u)
      // The potential of the body force g (METHOD.md "Momentum"): -m g . r.
      if (has_gravity)
        s.gravity -= m * (fluid.gravity_x * particles.x[i] + fluid.gravity_y * particles.y[i]);
      s.px += m * vx;
      s.py += m * vy;
      s.density_sum += rho;
      s.density_min = std::min(s.density_min, rho);
      s.density_max = std::max(s.density_max, rho);
      s.max_speed2 = std::max(s.max_speed2, speed2);
      ++s.fluid_count;
    }
    partial[static_cast<std::size_t>(b)] = s;
  });
  Partial total;
  for (const Partial& s : partial) {
    total.kinetic += s.kinetic;
    total.internal += s.internal;
    total.gravity += s.gravity;
    total.px += s.px;
    total.py += s.py;
    total.density_sum += s.density_sum;
    total.density_min = std::min(total.density_min, s.density_min);
    total.density_max = std::max(total.density_max, s.density_max);
    total.max_speed2 = std::max(total.max_speed2, s.max_speed2);
    total.fluid_count += s.fluid_count;
  }
  out.kinetic_energy = total.kinetic;
  out.internal_energy = total.internal;
  out.gravity_energy = total.gravity;
  out.total_energy = total.kinetic + total.internal + out.dissipated_energy;
  // Walls and gravity are conservative: their potentials complete the balance. Added only
  // when present, so the total of a scene without them is bit for bit what it was.
  if (out.wall_energy != 0.0) out.total_energy += out.wall_energy;
  if (has_gravity) out.total_energy += total.gravity;
  out.momentum_x = total.px;
  out.momentum_y = total.py;
  out.density_min = total.density_min;
  out.density_max = total.density_max;
  out.density_mean =
      total.fluid_count > 0 ? total.density_sum / static_cast<double>(total.fluid_count) : 0.0;
  out.max_speed = std::sqrt(total.max_speed2);
}

}  // namespace sph

#include "sph/vorticity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sph {
namespace {

/// n x n fluid particles on a square lattice of spacing 1/n filling the unit box, density 1.
Particles unit_lattice(int n) {
  Particles p;
  p.resize(static_cast<std::size_t>(n) * n);
  const double dx = 1.0 / n;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(j) * n + static_cast<std::size_t>(i);
      p.x[k] = (i + 0.5) * dx;
      p.y[k] = (j + 0.5) * dx;
      p.mass[k] = dx * dx;
      p.density[k] = 1.0;
      p.id[k] = static_cast<std::uint32_t>(k);
    }
  }
  return p;
}

// Oracle: a rigid rotation v = Omega (-(y - 1/2), x - 1/2) has omega = 2 Omega everywhere.
// In the bulk (farther than 2h from the closed edges, where the kernel is whole) the
// estimate on a square lattice is off only by the lattice's kernel moment: the sum of
// -V_j F_ij r_ij^2 is 2 to about 1 % at h = 1.3 dx (measured 1.05 %); within 2 %.
TEST(Vorticity, RigidRotationIsTwiceTheAngularVelocity) {
  Particles p = unit_lattice(40);
  const double omega = 3.0, h = 1.3 / 40;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = -omega * (p.y[i] - 0.5);
    p.vy[i] = omega * (p.x[i] - 0.5);
  }
  const std::vector<double> w = vorticity(p, Domain{1.0, 1.0, false, false}, h);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool bulk = std::min({p.x[i], p.y[i], 1.0 - p.x[i], 1.0 - p.y[i]}) > 2.0 * h;
    if (!bulk) continue;
    EXPECT_NEAR(w[i], 2.0 * omega, 0.02 * 2.0 * omega) << "particle " << i;
    ++checked;
  }
  EXPECT_GT(checked, 900);
}

// Oracle: the periodic shear u = U sin(2 pi y), v = 0 has omega = -dU/dy = -2 pi U cos(2 pi y).
// Kernel smoothing damps a sine of wavenumber k by about 1 - (k h)^2 / 4 (k h = 0.2 here:
// 1 %); the estimate must lie within 2 % of the amplitude everywhere, walls nowhere.
TEST(Vorticity, PeriodicShearMatchesTheAnalyticCurl) {
  Particles p = unit_lattice(32);
  const double u0 = 0.5, h = 1.0 / 32;
  const double k = 2.0 * std::numbers::pi;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.vx[i] = u0 * std::sin(k * p.y[i]);
  const std::vector<double> w = vorticity(p, Domain{1.0, 1.0, true, true}, h);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(w[i], -k * u0 * std::cos(k * p.y[i]), 0.02 * k * u0) << "particle " << i;
  }
}

// Oracle: v = (x, y) has divergence 2 and no vorticity; the standing wave u = U sin(2 pi x)
// has divergence 2 pi U cos(2 pi x) (within 2 % of the amplitude, as the shear's curl).
TEST(Vorticity, DivergenceOfAnExpansionAndOfAWave) {
  Particles p = unit_lattice(40);
  const double h = 1.3 / 40;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = p.x[i];
    p.vy[i] = p.y[i];
  }
  const Domain closed{1.0, 1.0, false, false};
  const std::vector<double> d = divergence(p, closed, h);
  const std::vector<double> w = vorticity(p, closed, h);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::min({p.x[i], p.y[i], 1.0 - p.x[i], 1.0 - p.y[i]}) <= 2.0 * h) continue;
    EXPECT_NEAR(d[i], 2.0, 0.04) << "particle " << i;
    EXPECT_NEAR(w[i], 0.0, 1e-12) << "particle " << i;
  }
  Particles wave = unit_lattice(32);
  const double k = 2.0 * std::numbers::pi, u0 = 0.01;
  for (std::size_t i = 0; i < wave.size(); ++i)
    wave.vx[i] = u0 * std::sin(k * wave.x[i]);
  const std::vector<double> dw = divergence(wave, Domain{1.0, 1.0, true, true}, 1.0 / 32);
  for (std::size_t i = 0; i < wave.size(); ++i)
    EXPECT_NEAR(dw[i], k * u0 * std::cos(k * wave.x[i]), 0.02 * k * u0) << "particle " << i;
}

// Wall particles get 0 and do not enter the sums: a wall moving fast changes nothing.
TEST(Vorticity, WallsAreSkipped) {
  Particles p = unit_lattice(20);
  const std::size_t wall = 0;
  p.kind[wall] = ParticleKind::wall;
  p.vx[wall] = 100.0;
  const std::vector<double> w = vorticity(p, Domain{1.0, 1.0, false, false}, 1.3 / 20);
  for (double v : w)
    EXPECT_EQ(v, 0.0);
}

// Two fluids side by side (rho = 1 for x < 1/2, 3 beyond; masses rho dx^2, as a lattice of
// each fluid has them): the estimates weigh each neighbour by its own volume m_j / rho_j,
// dx^2 on both sides, so across the interface they are those of one fluid: a rigid
// rotation's omega = 2 Omega and an expansion v = (x, y)'s div v = 2 everywhere in the bulk,
// the interface included, within 2 % (the lattice's kernel moment, as
// RigidRotationIsTwiceTheAngularVelocity; measured 1.05 %). Weighing by m_j / rho_i instead
// counts the heavier fluid's neighbours 3 times (and the lighter's 1/3 of a time) next to
// the interface: 75 % off at the worst particle there (the same sums in double precision
// by hand), both estimates.
TEST(Vorticity, TwoFluidsOfDifferentDensityGiveTheAnalyticCurlAndDivergence) {
  Particles p = unit_lattice(40);
  const double omega = 3.0, h = 1.3 / 40, dx = 1.0 / 40;
  Particles expansion = p;
  for (Particles* q : {&p, &expansion}) {
    for (std::size_t i = 0; i < q->size(); ++i) {
      q->density[i] = q->x[i] < 0.5 ? 1.0 : 3.0;
      q->mass[i] = q->density[i] * dx * dx;
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] = -omega * (p.y[i] - 0.5);
    p.vy[i] = omega * (p.x[i] - 0.5);
    expansion.vx[i] = expansion.x[i];
    expansion.vy[i] = expansion.y[i];
  }
  const Domain closed{1.0, 1.0, false, false};
  const std::vector<double> w = vorticity(p, closed, h);
  const std::vector<double> d = divergence(expansion, closed, h);
  int checked = 0, interface = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::min({p.x[i], p.y[i], 1.0 - p.x[i], 1.0 - p.y[i]}) <= 2.0 * h) continue;
    EXPECT_NEAR(w[i], 2.0 * omega, 0.02 * 2.0 * omega) << "particle " << i;
    EXPECT_NEAR(d[i], 2.0, 0.02 * 2.0) << "particle " << i;
    ++checked;
    if (std::abs(p.x[i] - 0.5) < 2.0 * h) ++interface;
  }
  EXPECT_GT(checked, 900);
  EXPECT_GT(interface, 100);  // the particles whose support crosses the interface
}

}  // namespace
}  // namespace sph

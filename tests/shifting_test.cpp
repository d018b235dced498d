// Particle shifting (src/sph/shifting.hpp): what the shift and its velocity correction must
// do on known arrangements, and what they do to the Taylor-Green vortex.
#include "sph/shifting.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core_fixtures.hpp"
#include "sph/neighbor_grid.hpp"
#include "sph/walls.hpp"

namespace sph {
namespace {

/// The particles of `s` sorted into the cell order of `grid` (the shifter's precondition),
/// each with the rest density (the lattice mass makes the unjittered lattice sum to rho0).
void prepare(testing::State& s, NeighborGrid& grid) {
  testing::sort_by_cell(s.particles, grid);
  std::fill(s.particles.density.begin(), s.particles.density.end(), s.params.fluid.rest_density);
}

ShiftingParams sun_2017() {
  ShiftingParams shift;
  shift.coefficient = 4.0;
  return shift;
}

/// One shift of the particles of `s` at time step `dt`; the grid is rebuilt on the result
/// (positions wrapped into the box, arrays re-sorted).
void shift_once(testing::State& s, const ShiftingParams& params, double dt) {
  NeighborGrid grid(s.params.domain, 2.0 * s.params.smoothing_length);
  prepare(s, grid);
  ParticleShifter shifter(params, s.params.smoothing_length, s.params.fluid.rest_density, 1);
  shifter.apply(s.particles, s.particles.size(), grid, dt);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.x[i] -=
        s.params.domain.width * std::floor(s.particles.x[i] / s.params.domain.width);
    s.particles.y[i] -=
        s.params.domain.height * std::floor(s.particles.y[i] / s.params.domain.height);
  }
}

/// Root-mean-square deviation of the nearest-neighbour distance from its mean, relative to
/// the mean: 0 on a perfect lattice, larger the more irregular the arrangement.
double nearest_neighbour_spread(const testing::State& s) {
  const Particles& p = s.particles;
  const double w = s.params.domain.width, hgt = s.params.domain.height;
  std::vector<double> nearest(p.size(), 1e300);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      const double dx = min_image(p.x[i] - p.x[j], w, 0.5 * w);
      const double dy = min_image(p.y[i] - p.y[j], hgt, 0.5 * hgt);
      nearest[i] = std::min(nearest[i], std::hypot(dx, dy));
    }
  }
  double mean = 0.0;
  for (const double d : nearest)
    mean += d;
  mean /= static_cast<double>(nearest.size());
  double var = 0.0;
  for (const double d : nearest)
    var += (d - mean) * (d - mean);
  return std::sqrt(var / static_cast<double>(nearest.size())) / mean;
}

// By symmetry every neighbour's grad W has its mirror image on a perfect lattice, so the
// concentration gradient, and with it the shift, vanishes to round-off: shifting must not
// disturb an arrangement that is already regular (square and hexagonal).
TEST(Shifting, ZeroOnAPerfectLattice) {
  for (const Lattice lattice : {Lattice::square, Lattice::hex}) {
    testing::State s =
        testing::lattice_state(1.0, 1.0, 0.04, testing::taylor_green, 0.0, lattice, 1.5);
    const double dt = 0.25 * s.params.smoothing_length / s.params.fluid.sound_speed;
    NeighborGrid grid(s.params.domain, 2.0 * s.params.smoothing_length);
    prepare(s, grid);
    ParticleShifter shifter(sun_2017(), s.params.smoothing_length, s.params.fluid.rest_density, 1);
    shifter.apply(s.particles, s.particles.size(), grid, dt);
    double largest = 0.0;
    for (std::size_t i = 0; i < s.particles.size(); ++i)
      largest = std::max(largest, std::hypot(shifter.shift_x()[i], shifter.shift_y()[i]));
    // Tolerance: 1e-12 h, round-off of sums of ~30 terms of size ~1/h^3 times D ~ h U dt.
    EXPECT_LT(largest, 1e-12 * s.params.smoothing_length) << static_cast<int>(lattice);
  }
}

std::array<double, 2> uniform_flow(double, double) {
  return {1.0, 0.0};
}

/// Generalised walls around a closed box as the shifter sees them (walls.hpp's
/// WallNeighbours, as ForceEvaluator::wall_neighbours() gives them): the lattice continued
/// `layers` rows beyond every edge, each particle of volume `volume` (the fluid's, m / rho0,
/// as the walls' extrapolated density is rho0 in a fluid at rest) and of velocity `velocity`
/// at its place.
struct WallFixture {
  NeighborGrid grid;
  std::vector<double> x, y, vx, vy, volume;
  std::vector<std::uint8_t> near;
  WallNeighbours view() const {
    return {.grid = &grid,
            .x = x.data(),
            .y = y.data(),
            .vx = vx.data(),
            .vy = vy.data(),
            .volume = volume.data(),
            .near = near.data()};
  }
};

WallFixture box_walls(const Domain& box, const LatticeParams& lattice, double support, int layers,
                      double volume, const VelocityFunction& velocity) {
  WallFixture w{NeighborGrid(box, support), {}, {}, {}, {}, {}, {}};
  WallLayout sides;
  sides.left = sides.right = sides.bottom = sides.top = true;
  const LatticeLayout layout = lattice_layout(box, lattice);
  std::vector<double> px, py;
  for (const WallPoint& p : generalised_wall_points(box, sides, layout, layers)) {
    px.push_back(p[0]);
    py.push_back(p[1]);
  }
  w.grid.build(px.data(), py.data(), px.size());
  for (const std::uint32_t k : w.grid.sorted()) {
    w.x.push_back(px[k]);
    w.y.push_back(py[k]);
    const std::array<double, 2> v = velocity(px[k], py[k]);
    w.vx.push_back(v[0]);
    w.vy.push_back(v[1]);
    w.volume.push_back(volume);
  }
  const auto& start = w.grid.cell_start();
  for (std::uint32_t c = 0; c < static_cast<std::uint32_t>(w.grid.cell_count()); ++c) {
    bool any = false;
    for (const StencilSegment& seg : w.grid.stencil(c))
      any = any || start[seg.last_cell + 1] > start[seg.first_cell];
    w.near.push_back(any ? 1 : 0);
  }
  return w;
}

/// The unit box closed on every side, filled with a square lattice of spacing 0.05 at
/// h/dx = 2 (Wendland C2, the cavity's), velocity `velocity`, jitter `jitter` dx.
testing::State closed_box_state(const VelocityFunction& velocity, double jitter) {
  testing::State s = testing::lattice_state(1.0, 1.0, 0.05, velocity, jitter, Lattice::square, 2.0,
                                            KernelKind::wendland_c2);
  s.params.domain.periodic_x = s.params.domain.periodic_y = false;
  return s;
}

std::array<double, 2> diagonal_flow(double, double) {
  return {0.6, 0.8};
}

// Generalised walls continue the lattice beyond the box's edges, so a perfect lattice that
// fills the box has an even concentration up to the walls when their particles enter the
// sums (ParticleShifter::apply's `walls`): no particle moves, to rounding. Without them the
// concentration falls toward every edge and the outer rows are pushed out through the wall,
// the reason shifting is refused beside a free surface or a repulsive wall.
TEST(Shifting, BesideGeneralisedWallsAPerfectLatticeStaysPut) {
  testing::State s = closed_box_state(diagonal_flow, 0.0);
  const double h = s.params.smoothing_length;
  const double dx = 0.05, dt = 0.25 * h / s.params.fluid.sound_speed;
  LatticeParams lattice;
  lattice.spacing = dx;
  lattice.h_over_dx = 2.0;
  const WallFixture walls =
      box_walls(s.params.domain, lattice, 2.0 * h, 4,
                s.particles.mass[0] / s.params.fluid.rest_density, diagonal_flow);
  const WallNeighbours view = walls.view();
  for (const bool with_walls : {true, false}) {
    testing::State t = s;
    NeighborGrid grid(t.params.domain, 2.0 * h);
    prepare(t, grid);
    ParticleShifter shifter(sun_2017(), h, t.params.fluid.rest_density, 1);
    shifter.apply(t.particles, t.particles.size(), grid, dt, nullptr, nullptr, nullptr,
                  with_walls ? &view : nullptr);
    double largest = 0.0, outward = 0.0;  // outward: the least |dr| of an edge particle
    bool every_edge_particle_out = true;
    for (std::size_t i = 0; i < t.particles.size(); ++i) {
      const double sx = shifter.shift_x()[i], sy = shifter.shift_y()[i];
      largest = std::max(largest, std::hypot(sx, sy));
      const double x0 = t.particles.x[i] - sx, y0 = t.particles.y[i] - sy;
      if (x0 < dx && y0 > 2.0 * h && y0 < 1.0 - 2.0 * h) {  // the left column, off the corners
        every_edge_particle_out = every_edge_particle_out && sx < 0.0;
        outward = outward == 0.0 ? -sx : std::min(outward, -sx);
      }
    }
    if (with_walls) {
      // Tolerance: 1e-12 h, as on the periodic lattice (ZeroOnAPerfectLattice).
      EXPECT_LT(largest, 1e-12 * h);
    } else {
      EXPECT_TRUE(every_edge_particle_out);
      // |dr| ~ D |grad C| with D = A h U dt (A = 4, U = |v| = 1) and |grad C| ~ 1 / h at the
      // edge: at least a tenth of that.
      EXPECT_GT(outward, 0.1 * 4.0 * dt) << outward;
    }
  }
}

// The Taylor correction's gradient with the walls' (ghost) velocities in its sums is still
// the renormalised one: for a linear field continued into the walls it is exact, so a
// jittered lattice's shift dr changes v by (dr . grad) v exactly, at the walls too.
TEST(Shifting, BesideGeneralisedWallsTheTaylorCorrectionIsExactForALinearField) {
  const auto linear = [](double x, double y) {
    return std::array<double, 2>{0.3 + 0.5 * y, -0.2 + 0.4 * x - 0.1 * y};
  };
  testing::State s = closed_box_state(linear, 0.1);
  const double h = s.params.smoothing_length;
  const double dt = 0.25 * h / s.params.fluid.sound_speed;
  LatticeParams lattice;
  lattice.spacing = 0.05;
  lattice.h_over_dx = 2.0;
  const WallFixture walls = box_walls(s.params.domain, lattice, 2.0 * h, 4,
                                      s.particles.mass[0] / s.params.fluid.rest_density, linear);
  const WallNeighbours view = walls.view();
  NeighborGrid grid(s.params.domain, 2.0 * h);
  prepare(s, grid);
  const std::vector<double> vx0 = s.particles.vx, vy0 = s.particles.vy;
  ShiftingParams params = sun_2017();
  params.correct_velocity = true;
  ParticleShifter shifter(params, h, s.params.fluid.rest_density, 1);
  shifter.apply(s.particles, s.particles.size(), grid, dt, nullptr, nullptr, nullptr, &view);
  double largest_shift = 0.0;
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const double sx = shifter.shift_x()[i], sy = shifter.shift_y()[i];
    largest_shift = std::max(largest_shift, std::hypot(sx, sy));
    // Tolerance: 1e-12 of |v| ~ 1: rounding of the renormalised sums.
    EXPECT_NEAR(s.particles.vx[i] - vx0[i], 0.5 * sy, 1e-12) << i;
    EXPECT_NEAR(s.particles.vy[i] - vy0[i], 0.4 * sx - 0.1 * sy, 1e-12) << i;
  }
  EXPECT_GT(largest_shift, 1e-6 * h);  // the jitter is shifted: the check is not empty
}

// The shift is a diffusion of the particle concentration (Lind et al. 2012): a jittered
// lattice (jitter 0.1 dx) must relax toward a regular arrangement. 40 shifts at the
// Courant step of c = 10, U = 1 (D = 4 h U dt, the Sun et al. 2017 magnitude) must at least
// halve the spread of nearest-neighbour distances, on both lattices, and more shifts must
// not undo it (the diffusion is stable at this D).
TEST(Shifting, PerturbedLatticeGetsMoreRegular) {
  for (const Lattice lattice : {Lattice::square, Lattice::hex}) {
    testing::State s = testing::lattice_state(1.0, 1.0, 0.04, uniform_flow, 0.1, lattice, 1.5);
    const double dt = 0.25 * s.params.smoothing_length / s.params.fluid.sound_speed;
    const double before = nearest_neighbour_spread(s);
    for (int k = 0; k < 40; ++k)
      shift_once(s, sun_2017(), dt);
    const double after = nearest_neighbour_spread(s);
    for (int k = 0; k < 200; ++k)
      shift_once(s, sun_2017(), dt);
    const double long_after = nearest_neighbour_spread(s);
    EXPECT_LT(after, 0.5 * before) << static_cast<int>(lattice);
    EXPECT_LT(long_after, after) << static_cast<int>(lattice);
    std::printf("lattice %d: spread %.4f -> %.4f -> %.4f\n", static_cast<int>(lattice), before,
                after, long_after);
  }
}

// Lind et al. (2012): after the shift, v_i + (dr_i . grad) v_i with the renormalised
// gradient (Randles & Libersky 1996) is first-order consistent, so it reproduces a linear
// velocity field v = v0 + G r at the new positions to round-off, on a disordered
// arrangement. Checked on the particles whose whole support lies inside the box (the
// linear field is not periodic: it jumps at the box's edge). Tolerance 1e-9 of the
// largest correction |G dr|: the sums are of ~50 terms and B is well conditioned.
TEST(Shifting, TaylorCorrectionReproducesALinearFieldExactly) {
  const double gxx = 0.7, gxy = -1.3, gyx = 0.4, gyy = -0.2, u0 = 0.3, v0 = -0.5;
  auto linear = [&](double x, double y) -> std::array<double, 2> {
    return {u0 + gxx * x + gxy * y, v0 + gyx * x + gyy * y};
  };
  testing::State s = testing::lattice_state(1.0, 1.0, 0.04, linear, 0.2, Lattice::hex, 1.5);
  const double h = s.params.smoothing_length;
  const double dt = 0.25 * h / s.params.fluid.sound_speed;
  NeighborGrid grid(s.params.domain, 2.0 * h);
  prepare(s, grid);
  const std::vector<double> x = s.particles.x, y = s.particles.y;
  ShiftingParams params = sun_2017();
  ParticleShifter shifter(params, h, s.params.fluid.rest_density, 1);
  shifter.apply(s.particles, s.particles.size(), grid, dt);
  const double margin = 2.0 * h + 0.1 * h;  // the support, and the largest shift
  double worst = 0.0, largest = 0.0;
  int checked = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::min({x[i], y[i], 1.0 - x[i], 1.0 - y[i]}) < margin) continue;
    const double dx = shifter.shift_x()[i], dy = shifter.shift_y()[i];
    const auto exact = linear(x[i] + dx, y[i] + dy);
    worst = std::max(worst, std::hypot(s.particles.vx[i] - exact[0], s.particles.vy[i] - exact[1]));
    largest = std::max(largest, std::hypot(gxx * dx + gxy * dy, gyx * dx + gyy * dy));
    ++checked;
  }
  ASSERT_GT(checked, 200);
  ASSERT_GT(largest, 1e-6 * h);  // the shifts are not trivially zero
  EXPECT_LT(worst, 1e-9 * largest) << "largest correction " << largest;
  // Without the correction the velocities are untouched.
  testing::State t = testing::lattice_state(1.0, 1.0, 0.04, linear, 0.2, Lattice::hex, 1.5);
  prepare(t, grid);
  const std::vector<double> vx = t.particles.vx;
  params.correct_velocity = false;
  ParticleShifter plain(params, h, t.params.fluid.rest_density, 1);
  plain.apply(t.particles, t.particles.size(), grid, dt);
  EXPECT_EQ(t.particles.vx, vx);
}

/// The shifts dr_i of one shift of a jittered hex lattice (jitter 0.05 dx) moving
/// uniformly at speed `speed` along x, at time step `dt`, in the grid's order (the same
/// arrangement and order for every speed).
std::vector<std::array<double, 2>> shifts_at_speed(double speed, double dt) {
  testing::State s = testing::lattice_state(
      1.0, 1.0, 0.04,
      [speed](double, double) {
        return std::array<double, 2>{speed, 0.0};
      },
      0.05, Lattice::hex, 1.5);
  NeighborGrid grid(s.params.domain, 2.0 * s.params.smoothing_length);
  prepare(s, grid);
  ParticleShifter shifter(sun_2017(), s.params.smoothing_length, s.params.fluid.rest_density, 1);
  shifter.apply(s.particles, s.particles.size(), grid, dt);
  std::vector<std::array<double, 2>> dr(s.particles.size());
  for (std::size_t i = 0; i < dr.size(); ++i)
    dr[i] = {shifter.shift_x()[i], shifter.shift_y()[i]};
  return dr;
}

// The shift's magnitude is D = A h U dt (Sun et al. 2017 eq. 7, CFL Ma (2h)^2 with
// CFL Ma = U dt / h; shifting.hpp): linear in the flow's speed U. At U = 0.1, 1 and 10 on
// the same arrangement: at a fixed dt every dr_i is U times U = 1's, and at a fixed U dt
// (dt = dt_1 / U) it is U = 1's own. dt_1 is a tenth of the Courant step of c = 10, so that
// no shift reaches the cap max_shift h (checked: the largest below half of it, where dr
// would no longer be linear in D). Tolerance 1e-12 of the largest shift: D is one product
// with U = sqrt(max |v|^2), the sums are the same bits at every speed.
TEST(Shifting, MagnitudeIsLinearInTheFlowSpeed) {
  const double h = 1.5 * 0.04, dt1 = 0.1 * 0.25 * h / 10.0;
  const std::vector<std::array<double, 2>> unit = shifts_at_speed(1.0, dt1);
  double largest = 0.0;
  for (const auto& d : unit)
    largest = std::max(largest, std::hypot(d[0], d[1]));
  ASSERT_GT(largest, 1e-4 * h);  // the jitter gives shifts to compare
  for (const double speed : {0.1, 1.0, 10.0}) {
    const std::vector<std::array<double, 2>> fixed_dt = shifts_at_speed(speed, dt1);
    const std::vector<std::array<double, 2>> fixed_u_dt = shifts_at_speed(speed, dt1 / speed);
    ASSERT_EQ(fixed_dt.size(), unit.size());
    double worst_dt = 0.0, worst_u_dt = 0.0, biggest = 0.0;
    for (std::size_t i = 0; i < unit.size(); ++i) {
      worst_dt = std::max(worst_dt, std::hypot(fixed_dt[i][0] - speed * unit[i][0],
                                               fixed_dt[i][1] - speed * unit[i][1]));
      worst_u_dt = std::max(
          worst_u_dt, std::hypot(fixed_u_dt[i][0] - unit[i][0], fixed_u_dt[i][1] - unit[i][1]));
      biggest = std::max(biggest, std::hypot(fixed_dt[i][0], fixed_dt[i][1]));
    }
    ASSERT_LT(biggest, 0.5 * 0.1 * h) << "U = " << speed;  // below the cap: linear in D
    EXPECT_LT(worst_dt, 1e-12 * speed * largest) << "U = " << speed << " at a fixed dt";
    EXPECT_LT(worst_u_dt, 1e-12 * largest) << "U = " << speed << " at a fixed U dt";
  }
}

/// A jittered Taylor-Green vortex (hex, h/dx = 2, jitter 0.05 dx, the background pressure
/// subtracted: taylor_green_shifted.toml's settings) at spacing `spacing`, with or without
/// shifting (A = 3).
/// The vortex on the jittered hex lattice, or with `at_rest` a regular lattice at rest.
testing::State taylor_green_state(double spacing, bool shifted, bool at_rest = false) {
  testing::State s =
      testing::lattice_state(1.0, 1.0, spacing, at_rest ? testing::at_rest : testing::taylor_green,
                             at_rest ? 0.0 : 0.05, Lattice::hex, 2.0);
  s.params.fluid.background_pressure = 100.0;  // c^2 rho0 / gamma (docs/NUMERICS.md)
  s.params.threads = 1;  // one thread unless a test asks for more (the machine may be shared)
  if (shifted) s.params.shifting.coefficient = 3.0;
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The shift's pair sweep adds to each particle in the row groups' fixed order, and the
// global speed U is a max: every array is bitwise equal on 1 and 2 threads (leapfrog and
// predictor-corrector, 20 steps of the shifted vortex, ~460 particles).
TEST(Shifting, SameBitsOnOneAndTwoThreads) {
  for (const Integrator integrator : {Integrator::leapfrog, Integrator::predictor_corrector}) {
    std::vector<Particles> results;
    for (const int threads : {1, 2}) {
      testing::State s = taylor_green_state(1.0 / 20.0, true);
      s.params.threads = threads;
      s.params.min_particles_per_thread = 1;  // 460 particles on 2 threads
      s.params.time.integrator = integrator;
      Simulation sim(s.params, s.particles);
      for (int k = 0; k < 20; ++k)
        ASSERT_EQ(sim.step(), StepStatus::ok);
      results.push_back(sim.particles());
    }
    EXPECT_EQ(results[0].id, results[1].id);
    EXPECT_TRUE(same_bits(results[0].x, results[1].x));
    EXPECT_TRUE(same_bits(results[0].y, results[1].y));
    EXPECT_TRUE(same_bits(results[0].vx, results[1].vx));
    EXPECT_TRUE(same_bits(results[0].vy, results[1].vy));
    EXPECT_TRUE(same_bits(results[0].density, results[1].density));
  }
}

// One shift (with the velocity correction, and a second velocity field as leapfrog's
// v(n+1/2)) of the jittered vortex: every array bitwise equal on 1 and 2 threads and in
// the pair sweep's baseline and AVX2 copies (pair_sweeps.hpp), ~460 particles.
TEST(Shifting, SameBitsOnEveryThreadCountAndInstructionSet) {
  struct Result {
    Particles particles;
    std::vector<double> extra_vx, extra_vy, shift_x;
  };
  auto shifted = [](int threads, sweeps::Isa isa) {
    testing::State s = taylor_green_state(1.0 / 20.0, true);
    NeighborGrid grid(s.params.domain, 2.0 * s.params.smoothing_length);
    prepare(s, grid);
    for (std::size_t i = 0; i < s.particles.size(); ++i)  // densities that vary
      s.particles.density[i] *= 1.0 + 0.01 * std::sin(3.0 * static_cast<double>(i));
    Result r{s.particles, s.particles.vx, s.particles.vy, {}};
    ParticleShifter shifter(s.params.shifting, s.params.smoothing_length,
                            s.params.fluid.rest_density, threads, isa);
    const double dt = 0.25 * s.params.smoothing_length / s.params.fluid.sound_speed;
    shifter.apply(r.particles, r.particles.size(), grid, dt, r.extra_vx.data(), r.extra_vy.data());
    r.shift_x = shifter.shift_x();
    return r;
  };
  const Result one = shifted(1, sweeps::Isa::baseline);
  EXPECT_GT(*std::max_element(one.shift_x.begin(), one.shift_x.end()), 0.0);
  std::vector<Result> others = {shifted(2, sweeps::Isa::baseline)};
  for (const sweeps::Isa isa : {sweeps::Isa::avx2, sweeps::Isa::avx512}) {
    if (!sweeps::available(isa)) continue;
    others.push_back(shifted(1, isa));
    others.push_back(shifted(2, isa));
  }
  for (const Result& other : others) {
    EXPECT_TRUE(same_bits(one.particles.x, other.particles.x));
    EXPECT_TRUE(same_bits(one.particles.y, other.particles.y));
    EXPECT_TRUE(same_bits(one.particles.vx, other.particles.vx));
    EXPECT_TRUE(same_bits(one.particles.vy, other.particles.vy));
    EXPECT_TRUE(same_bits(one.extra_vx, other.extra_vx));
    EXPECT_TRUE(same_bits(one.extra_vy, other.extra_vy));
    EXPECT_TRUE(same_bits(one.shift_x, other.shift_x));
  }
  // The second velocity field gets the same correction as the first.
  EXPECT_TRUE(same_bits(one.particles.vx, one.extra_vx));
}

// Leapfrog keeps v(n+1/2) apart from the evaluation's velocity when a force reads the
// velocity (artificial viscosity); the shift must correct both. With alpha = 1e-12 the
// forces are those of the inviscid run to ~1e-12, so after 20 steps the two runs (one on
// each code path) must agree to 1e-9 in every velocity (measured 3e-13). Correcting a stale
// copy of v(n+1/2), or taking the gradient from the prediction v(n+1) instead, made them
// differ by 2e-2 and 3e-4 (at A = 2, jitter 0.1).
TEST(Shifting, LeapfrogCorrectsTheHalfStepVelocityToo) {
  testing::State a = taylor_green_state(1.0 / 20.0, true);
  testing::State b = taylor_green_state(1.0 / 20.0, true);
  b.params.fluid.viscosity.alpha = 1e-12;
  Simulation inviscid(a.params, a.particles), viscous(b.params, b.particles);
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(inviscid.step(), StepStatus::ok);
    ASSERT_EQ(viscous.step(), StepStatus::ok);
  }
  const Particles& p = inviscid.particles();
  const Particles& q = viscous.particles();
  ASSERT_EQ(p.id, q.id);
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::hypot(p.vx[i] - q.vx[i], p.vy[i] - q.vy[i]));
  EXPECT_LT(worst, 1e-9);
}

// Off means off: coefficient 0 (the default) leaves the run bit-identical to one without
// the shifting group, whatever the other shifting parameters say.
TEST(Shifting, CoefficientZeroIsThePlainRun) {
  testing::State a = taylor_green_state(1.0 / 30.0, false);
  testing::State b = taylor_green_state(1.0 / 30.0, false);
  b.params.shifting.anti_clumping = 0.7;
  b.params.shifting.max_shift = 0.3;
  Simulation plain(a.params, a.particles), off(b.params, b.particles);
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(plain.step(), StepStatus::ok);
    ASSERT_EQ(off.step(), StepStatus::ok);
  }
  EXPECT_TRUE(same_bits(plain.particles().x, off.particles().x));
  EXPECT_TRUE(same_bits(plain.particles().vx, off.particles().vx));
  EXPECT_FALSE(plain.active_terms().particle_shifting);
}

// The core refuses what the shift does not support, walls (the concentration gradient at a
// wall pushes particles into it; tests/scene_test.cpp), and bad parameters; continuity
// density it accepts (the shift then moves the position only).
TEST(Shifting, RefusesBadParametersAndAcceptsContinuityDensity) {
  testing::State s = taylor_green_state(1.0 / 30.0, true);
  s.params.fluid.density = DensityMethod::continuity;
  EXPECT_NO_THROW(Simulation(s.params, s.particles));
  testing::State t = taylor_green_state(1.0 / 30.0, true);
  t.params.shifting.max_shift = 0.0;
  EXPECT_THROW(Simulation(t.params, t.particles), std::invalid_argument);
  t.params.shifting.max_shift = 0.1;
  t.params.shifting.anti_clumping = -1.0;
  EXPECT_THROW(Simulation(t.params, t.particles), std::invalid_argument);
  t.params.shifting.anti_clumping = 0.2;
  t.params.shifting.anti_clumping_exponent = 13.0;
  EXPECT_THROW(Simulation(t.params, t.particles), std::invalid_argument);
}

// The pair loop writes one set of sums per particle of the grid: a grid that does not hold
// exactly the `fluid` particles is refused rather than written past the shifter's arrays.
TEST(Shifting, RefusesAGridOfOtherParticles) {
  testing::State s = taylor_green_state(1.0 / 20.0, true);
  NeighborGrid grid(s.params.domain, 2.0 * s.params.smoothing_length);
  prepare(s, grid);
  ParticleShifter shifter(s.params.shifting, s.params.smoothing_length, s.params.fluid.rest_density,
                          1);
  EXPECT_THROW(shifter.apply(s.particles, s.particles.size() - 1, grid, 1e-3),
               std::invalid_argument);
}

/// (KE(t)/KE(0), L1 speed error against the exact steady field) of a vortex run to t.
std::array<double, 2> taylor_green_metrics(testing::State s, double t_end) {
  s.params.time.t_end = t_end;
  Simulation sim(s.params, s.particles);
  auto kinetic = [](const Particles& p) {
    double ke = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      ke += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    return ke;
  };
  const double ke0 = kinetic(sim.particles());
  EXPECT_TRUE(testing::run_to_end(sim));
  const Particles& p = sim.particles();
  double error = 0.0, exact_sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto exact = testing::taylor_green(p.x[i], p.y[i]);
    const double exact_speed = std::hypot(exact[0], exact[1]);
    error += std::abs(std::hypot(p.vx[i], p.vy[i]) - exact_speed);
    exact_sum += exact_speed;
  }
  return {kinetic(p) / ke0, error / exact_sum};
}

// The point of shifting (docs/NUMERICS.md "Particle shifting"): on the inviscid vortex at
// 30^2 particles, t = 0.5, the shifted run's L1 speed error is under 0.05 and under a third
// of the plain run's on the same lattice (measured 0.032 against 0.19), and its kinetic
// energy ratio within 1 % of 1 (measured 0.9975; plain 0.962). About 1 s.
TEST(Shifting, TaylorGreenIsMoreAccurateThanPlain) {
  const auto plain = taylor_green_metrics(taylor_green_state(1.0 / 30.0, false), 0.5);
  const auto shifted = taylor_green_metrics(taylor_green_state(1.0 / 30.0, true), 0.5);
  std::printf("30^2, t = 0.5: plain KE %.4f L1 %.4f; shifted KE %.4f L1 %.4f\n", plain[0], plain[1],
              shifted[0], shifted[1]);
  EXPECT_LT(shifted[1], 0.05);
  EXPECT_LT(shifted[1], plain[1] / 3.0);
  EXPECT_NEAR(shifted[0], 1.0, 0.01);
}

/// taylor_green_state's shifted vortex run as delta+-SPH (Sun et al. 2017), the default
/// scene's method: Wendland C2, continuity density from rho0 with Antuono et al.'s (2010)
/// density diffusion (delta 0.1), anti-clumping R = 1, from rho0.
testing::State delta_plus_state(double spacing, bool at_rest = false) {
  testing::State s = taylor_green_state(spacing, true, at_rest);
  s.params.kernel = KernelKind::wendland_c2;
  s.params.fluid.density = DensityMethod::continuity;
  s.params.fluid.initial_density = InitialDensity::rest;
  s.params.fluid.diffusion.form = DensityDiffusion::antuono;
  s.params.shifting.anti_clumping = 1.0;
  return s;
}

// Why the default scene integrates the density (docs/NUMERICS.md "Particle shifting"): a
// shifted arrangement is never quite regular, and the summation density (S-11) turns what
// irregularity is left into pressure noise, while the continuity density, smoothed by the
// diffusion, does not. On the vortex at 30^2, t = 0.5, the delta+-SPH run's L1 speed error is
// under 0.025 and under 0.6 of the summation-density run's on the same lattice and kernel
// (measured 0.012 against 0.043), and its kinetic energy ratio within 1 % of 1 (0.996).
// About 1 s.
TEST(Shifting, WithContinuityDensityAndDiffusionTheVortexIsQuieter) {
  testing::State summation = taylor_green_state(1.0 / 30.0, true);
  summation.params.kernel = KernelKind::wendland_c2;
  summation.params.shifting.anti_clumping = 1.0;
  const testing::State plus = delta_plus_state(1.0 / 30.0);
  const auto a = taylor_green_metrics(summation, 0.5);
  const auto b = taylor_green_metrics(plus, 0.5);
  std::printf("30^2, t = 0.5: summation KE %.4f L1 %.4f; continuity + antuono KE %.4f L1 %.4f\n",
              a[0], a[1], b[0], b[1]);
  EXPECT_LT(b[1], 0.025);
  EXPECT_LT(b[1], 0.6 * a[1]);
  EXPECT_NEAR(b[0], 1.0, 0.01);
}

// The fluid fills the periodic box, so its volume sum_i m_i / rho_i is the box's area: with
// continuity density that holds only if the densities follow the shift's reordering of the
// particles (Simulation::Impl::shift adds the fall of the mean summation density). On the
// delta+-SPH vortex at 30^2 the volume stays within 5e-4 of the area to t = 0.5 (measured
// +1.3e-4; without the shift's mean change -2.1e-3, the integrated density's mean having
// risen).
TEST(Shifting, WithContinuityDensityTheFluidStillFillsTheBox) {
  testing::State s = delta_plus_state(1.0 / 30.0);
  s.params.time.t_end = 0.5;
  Simulation sim(s.params, s.particles);
  ASSERT_TRUE(testing::run_to_end(sim));
  double volume = 0.0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    volume += sim.particles().mass[i] / sim.particles().density[i];
  const double area = s.params.domain.width * s.params.domain.height;
  std::printf("30^2, t = 0.5: volume / area - 1 = %.2e\n", volume / area - 1.0);
  EXPECT_NEAR(volume / area, 1.0, 5e-4);
}

// At rest the shift moves nothing and its pair sweep does not run, so the shifter takes the
// mean density change's sums before the shift by a density sweep of its own: on a regular
// lattice at rest (no force, no flow) the delta+-SPH settings leave every density exactly as
// it started for 10 steps (a sum before the shift missing its pair terms would raise each by
// about the summation density itself).
TEST(Shifting, WithContinuityDensityAFluidAtRestKeepsItsDensityExactly) {
  const testing::State s = delta_plus_state(1.0 / 20.0, /*at_rest=*/true);
  Simulation sim(s.params, s.particles);
  for (int k = 0; k < 10; ++k)
    ASSERT_EQ(sim.step(), StepStatus::ok);
  const Particles& p = sim.particles();
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::abs(p.density[i] - s.params.fluid.rest_density));
  EXPECT_EQ(worst, 0.0);
}

// The shift's mean density change is a serial sum in cell order: continuity runs with
// shifting are bitwise the same on 1 and 2 threads too (leapfrog, 20 steps, ~460 particles).
TEST(Shifting, WithContinuityDensitySameBitsOnOneAndTwoThreads) {
  std::vector<Particles> results;
  for (const int threads : {1, 2}) {
    testing::State s = delta_plus_state(1.0 / 20.0);
    s.params.threads = threads;
    s.params.min_particles_per_thread = 1;
    Simulation sim(s.params, s.particles);
    for (int k = 0; k < 20; ++k)
      ASSERT_EQ(sim.step(), StepStatus::ok);
    results.push_back(sim.particles());
  }
  EXPECT_TRUE(same_bits(results[0].x, results[1].x));
  EXPECT_TRUE(same_bits(results[0].vx, results[1].vx));
  EXPECT_TRUE(same_bits(results[0].density, results[1].density));
}

}  // namespace
}  // namespace sph

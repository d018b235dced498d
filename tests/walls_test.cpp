// Walls (S-22, Monaghan 1994) and gravity: the force law and its potential, where wall
// particles go, the scene keys, and the physics the classic scenes must show: a particle
// thrown at a wall comes back, the dam break keeps its water inside the tank, a tank at
// rest holds p = rho0 g d, a channel at rest stays at rest, and leapfrog balances the
// energy with the wall and gravitational potentials in the total.
#include "sph/walls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene_run.hpp"
#include "sph/simulation.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;

using testing::scene_path;
using testing::SceneRun;
using testing::start;

fs::path write_scene(const std::string& name, const std::string& text) {
  return testing::write_scene("sph_walls_test", name, text);
}

/// The coarse dam break of the tests: dx = 4 mm (24 x 49 fluid particles), the walls'
/// spacing and cutoff following dx as the scene's comments prescribe.
const std::vector<std::string> kCoarseDamBreak{"particles.spacing=0.004", "walls.spacing=0.002",
                                               "walls.cutoff=0.004"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// ---------------------------------------------------------------------------------------------
// The force law.

// phi is the potential of the force: a(r) = -dphi/dr r_hat, checked by central differences
// (relative error < 1e-6) on both sides of the potential's minimum-free range r < r0;
// phi(r0) = a(r0) = 0, nothing beyond r0, and repulsive inside it (p1 > p2).
TEST(WallForceLaw, PotentialIsTheForcesAntiderivative) {
  for (const auto& [p1, p2] : {std::pair{12.0, 4.0}, std::pair{6.0, 3.0}, std::pair{4.0, 2.0}}) {
    WallParams params;
    params.strength = 9.81;
    params.cutoff = 0.002;
    params.exponent_1 = p1;
    params.exponent_2 = p2;
    const WallForceLaw law(params);
    const double r0 = params.cutoff;
    for (double r = 0.6 * r0; r < r0; r += 0.01 * r0) {
      const double step = 1e-6 * r0;
      const double derivative =
          (law.potential((r + step) * (r + step)) - law.potential((r - step) * (r - step))) /
          (2.0 * step);
      const double radial = law.acceleration_factor(r * r) * r;  // a . r_hat
      EXPECT_GT(radial, 0.0) << "r/r0 = " << r / r0;
      EXPECT_NEAR(-derivative, radial, 1e-6 * radial) << "p1 = " << p1 << ", r/r0 = " << r / r0;
      double factor = 0.0, potential = 0.0;
      law.evaluate(r * r, factor, potential);
      EXPECT_DOUBLE_EQ(factor, law.acceleration_factor(r * r));
      EXPECT_DOUBLE_EQ(potential, law.potential(r * r));
    }
    EXPECT_NEAR(law.potential(r0 * r0 * (1.0 - 1e-15)), 0.0, 1e-12 * params.strength);
    EXPECT_NEAR(law.acceleration_factor(r0 * r0 * (1.0 - 1e-15)), 0.0,
                1e-12 * params.strength / (r0 * r0));
    EXPECT_EQ(law.potential(1.01 * r0 * r0), 0.0);
    EXPECT_EQ(law.acceleration_factor(1.01 * r0 * r0), 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Where wall particles go.

// Box edges carry particles at the midpoints of equal intervals: in a closed box 50 + 50
// + 25 + 25 at spacing 0.01, none twice; in a channel periodic in x the floor and ceiling
// tile the period (no particle at both x = 0 and x = width), and a fluid column at
// (i + 1/2) dx sits between two of them. Sides on a periodic axis and segment points
// outside a closed box are refused; a region's outline follows the region.
TEST(WallPoints, BoxChannelSegmentsAndRegion) {
  Domain box;
  box.width = 0.5;
  box.height = 0.25;
  box.periodic_x = box.periodic_y = false;
  WallLayout layout;
  layout.spacing = 0.01;
  layout.left = layout.right = layout.bottom = layout.top = true;
  const auto points = wall_points(box, layout);
  EXPECT_EQ(points.size(), 2u * 50 + 2u * 25);
  for (const auto& p : points) {
    EXPECT_TRUE(p[0] == 0.0 || p[0] == 0.5 || p[1] == 0.0 || p[1] == 0.25);
    // Along its edge each sits at (k + 1/2) spacing.
    const double along = (p[1] == 0.0 || p[1] == 0.25) ? p[0] : p[1];
    EXPECT_NEAR(std::fmod(along / 0.01, 1.0), 0.5, 1e-9);
  }

  Domain channel = box;
  channel.periodic_x = true;
  WallLayout floor_and_ceiling;
  floor_and_ceiling.spacing = 0.01;
  floor_and_ceiling.bottom = floor_and_ceiling.top = true;
  const auto rows = wall_points(channel, floor_and_ceiling);
  EXPECT_EQ(rows.size(), 2u * 50);
  for (const auto& p : rows)
    EXPECT_LT(p[0], 0.5);
  EXPECT_THROW(wall_points(channel, layout), std::invalid_argument);

  WallLayout segment;
  segment.spacing = 0.01;
  segment.segments.push_back({0.2, 0.0, 0.2, 0.1});  // a vertical plate from the floor
  const auto plate = wall_points(box, segment);
  ASSERT_EQ(plate.size(), 11u);
  EXPECT_EQ(plate.front()[1], 0.0);
  EXPECT_DOUBLE_EQ(plate.back()[1], 0.1);
  segment.segments.push_back({0.2, 0.0, 0.2, 0.3});  // leaves the closed box
  EXPECT_THROW(wall_points(box, segment), std::invalid_argument);

  // The outline of a disc of radius 0.05: every point within one spacing of the circle.
  WallLayout outline;
  outline.spacing = 0.005;
  const auto disc = wall_points(
      box, outline, [](double x, double y) { return std::hypot(x - 0.25, y - 0.12) < 0.05; });
  EXPECT_GT(disc.size(), 40u);
  for (const auto& p : disc) {
    EXPECT_NEAR(std::hypot(p[0] - 0.25, p[1] - 0.12), 0.05, 0.005);
  }
}

// ---------------------------------------------------------------------------------------------
// Scene keys.

TEST(WallScene, KeysOverridesAndErrors) {
  const scene::Scene dam = scene::load_scene(scene_path("dam_break_repulsive"));
  EXPECT_FALSE(dam.sim.domain.periodic_x);
  EXPECT_FALSE(dam.sim.domain.periodic_y);
  EXPECT_EQ(dam.sim.fluid.gravity_y, -9.81);
  EXPECT_TRUE(dam.walls.left && dam.walls.right && dam.walls.bottom && dam.walls.top);
  EXPECT_EQ(dam.sim.walls.strength, 9.81);
  EXPECT_EQ(dam.sim.walls.exponent_1, 12.0);

  // Defaults: spacing dx / 2, cutoff dx, D = 0.05 c0^2 (docs/SCENES.md).
  const scene::Scene tank = scene::load_scene(scene_path("hydrostatic_repulsive"));
  EXPECT_DOUBLE_EQ(tank.walls.spacing, 0.00125);
  EXPECT_DOUBLE_EQ(tank.sim.walls.cutoff, 0.0025);
  EXPECT_DOUBLE_EQ(tank.sim.walls.strength, 0.05 * 9.9 * 9.9);

  // --set reaches every new key.
  const scene::Scene changed = scene::load_scene(
      scene_path("dam_break_repulsive"),
      {"walls.strength=20", "fluid.gravity=[0.0, -1.0]", "walls.sides=[\"bottom\"]",
       "walls.in_density=true", "walls.segments=[[0.2, 0.0, 0.2, 0.05]]"});
  EXPECT_EQ(changed.sim.walls.strength, 20.0);
  EXPECT_EQ(changed.sim.fluid.gravity_y, -1.0);
  EXPECT_TRUE(changed.walls.bottom && !changed.walls.left);
  EXPECT_TRUE(changed.sim.walls.in_density);
  ASSERT_EQ(changed.walls.segments.size(), 1u);
  EXPECT_EQ(changed.walls.segments[0].y1, 0.05);

  // The resolved scene reads back to the same text.
  const std::string text = scene::to_toml(dam);
  EXPECT_EQ(scene::to_toml(scene::load_scene(write_scene("dam_resolved", text))), text);

  // Errors name the file, line and key.
  auto error = [](const fs::path& file, const std::vector<std::string>& overrides = {}) {
    try {
      scene::load_scene(file, overrides);
    } catch (const scene::SceneError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const fs::path periodic_wall = write_scene("periodic_wall", "[walls]\nsides = [\"left\"]\n");
  EXPECT_EQ(error(periodic_wall), periodic_wall.string() +
                                      ":2:9: key 'walls.sides': 'left' needs a closed axis: set "
                                      "domain.periodic_x = false");
  // Gravity along a periodic axis is a driving body force (its work is counted in the
  // dissipated energy: generalised_walls_test), not an error.
  const fs::path periodic_gravity =
      write_scene("periodic_gravity", "[fluid]\ngravity = [1.0, 0.0]\n");
  EXPECT_EQ(error(periodic_gravity), "");
  EXPECT_NE(error(scene_path("dam_break_repulsive"), {"walls.cutoff=0.01"})
                .find("--set walls.cutoff=0.01: "
                      "must lie in (0, 2h]"),
            std::string::npos);
  EXPECT_NE(error(scene_path("dam_break_repulsive"), {"walls.sides=[\"front\"]"})
                .find("'front' is not one of left | right | bottom | top"),
            std::string::npos);
  EXPECT_NE(error(scene_path("dam_break_repulsive"), {"fluid.density=summation"})
                .find("key 'fluid.initial_density': only the continuity density"),
            std::string::npos);
  EXPECT_NE(error(scene_path("dam_break_repulsive"), {"walls.segments=[[0.2, 0.0, 0.2, 0.3]]"})
                .find("outside the box"),
            std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// The core: walls, gravity and closed axes.

/// The dam break's box, walls and force law with one fluid particle at (x, y), velocity
/// (0, vy); the dam break's own time step (its Courant and wall bounds).
Simulation lone_particle(const scene::Scene& dam, double x, double y, double vy,
                         bool adaptive = false) {
  const std::vector<WallPoint> walls = wall_points(dam.sim.domain, dam.walls);
  Particles p;
  p.resize(1);
  p.x[0] = x;
  p.y[0] = y;
  p.vy[0] = vy;
  p.mass[0] = 1.0;
  p.density[0] = dam.sim.fluid.rest_density;
  append_walls(p, walls, 1.0, dam.sim.fluid.rest_density);
  SimulationParams params = dam.sim;
  params.time.t_end = 1.0;
  params.time.adaptive = adaptive;
  params.threads = 1;
  return Simulation(params, std::move(p));
}

// A fluid particle thrown at the floor head-on, at the dam break's largest expected speed
// U = 2 sqrt(g H) (Ritter's front speed, H = 0.2 m; U^2 / 2 = 0.4 D) and at twice it,
// aimed at a wall particle and between two, with the scene's own time step: it never gets
// closer than 0.6 r0 to the wall line, is turned back, and at U leaves with its incoming
// speed within 0.5 % (the force is conservative); at 2 U within 25 %.
TEST(Walls, HeadOnParticleIsTurnedBackWithoutCrossing) {
  const scene::Scene dam = scene::load_scene(scene_path("dam_break_repulsive"));
  const double g = -dam.sim.fluid.gravity_y;
  const double largest_speed = 2.0 * std::sqrt(g * 0.2);
  const double r0 = dam.sim.walls.cutoff, ds = dam.walls.spacing;
  for (const double speed : {largest_speed, 2.0 * largest_speed}) {
    for (const double x : {0.25, 0.25 + 0.5 * ds}) {
      const double y_start = 3.0 * r0;
      Simulation sim = lone_particle(dam, x, y_start, -speed);
      double lowest = y_start;
      bool returned = false;
      for (int k = 0; k < 20000 && !returned; ++k) {
        ASSERT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
        lowest = std::min(lowest, sim.particles().y[0]);
        returned = sim.particles().vy[0] > 0.0 && sim.particles().y[0] >= y_start;
      }
      ASSERT_TRUE(returned) << "speed " << speed << ", x " << x;
      EXPECT_GT(lowest, 0.6 * r0) << "speed " << speed << ", x " << x;
      // Back at y_start (between steps): compare v^2 - 2 g (y - y_start) with U^2.
      const double y = sim.particles().y[0], vy = sim.particles().vy[0];
      const double outgoing = std::sqrt(vy * vy + 2.0 * g * (y - y_start));
      // At twice the design speed the fixed step under-resolves the impact (the stiffness
      // at the closest approach is ~19 times that at r0): turned back, but not elastically.
      const double tolerance = speed > largest_speed ? 0.25 : 5e-3;
      EXPECT_NEAR(outgoing, speed, tolerance * speed) << "speed " << speed << ", x " << x;
      EXPECT_NEAR(sim.particles().x[0], x, 1e-9) << "a head-on particle is pushed straight back";
    }
  }
}

// The acceleration the sweep applies is minus the gradient of the wall energy the
// diagnostics report (a particle in a corner of the box, near two walls; central
// differences of Diagnostics::wall_energy, 1e-5 relative), and gravity adds g.
TEST(Walls, WallEnergyIsThePotentialOfTheWallForce) {
  const scene::Scene dam = scene::load_scene(scene_path("dam_break_repulsive"));
  const double r0 = dam.sim.walls.cutoff;
  const double x = 0.8 * r0, y = 0.75 * r0, step = 1e-7 * r0;
  auto energy = [&](double px, double py) {
    return lone_particle(dam, px, py, 0.0).diagnostics().wall_energy;
  };
  const Simulation sim = lone_particle(dam, x, y, 0.0);
  const double ax = sim.particles().ax[0], ay = sim.particles().ay[0] - dam.sim.fluid.gravity_y;
  const double gx = (energy(x + step, y) - energy(x - step, y)) / (2 * step);
  const double gy = (energy(x, y + step) - energy(x, y - step)) / (2 * step);
  EXPECT_GT(ax, 0.0);
  EXPECT_GT(ay, 0.0);
  EXPECT_NEAR(ax, -gx, 1e-5 * std::abs(ax));
  EXPECT_NEAR(ay, -gy, 1e-5 * std::abs(ay));
  EXPECT_NEAR(sim.diagnostics().gravity_energy, 9.81 * y, 1e-15);  // m = 1
}

/// min over fluid particles of the distance to the tank's edges (its wall lines).
double closest_to_edge(const Simulation& sim) {
  const Particles& p = sim.particles();
  const Domain& d = sim.params().domain;
  double closest = d.width;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    closest = std::min({closest, p.x[i], d.width - p.x[i], p.y[i], d.height - p.y[i]});
  }
  return closest;
}

// The dam break at dx = 4 mm to t = 0.3 s (T = 4.2), past the surge's impact on the right
// wall (t ~ 0.26 s): after every step each fluid particle is inside the tank and at least
// 0.5 r0 from every wall line (measured: 0.84 r0), and the wall particles have not moved.
TEST(Walls, DamBreakFluidNeverEntersAWall) {
  SceneRun run = start(scene_path("dam_break_repulsive"), kCoarseDamBreak);
  Simulation& sim = *run.sim;
  const double r0 = run.scene.sim.walls.cutoff;
  const Particles initial = sim.particles();
  double closest = closest_to_edge(sim);
  while (sim.time() < run.scene.sim.time.t_end * (1 - 1e-12)) {
    ASSERT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
    closest = std::min(closest, closest_to_edge(sim));
  }
  EXPECT_GT(closest, 0.5 * r0);
  std::printf("dam break: closest approach to a wall line %.3f r0\n", closest / r0);
  const Particles& p = sim.particles();
  std::size_t walls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::wall) continue;
    ++walls;
    const std::size_t k = static_cast<std::size_t>(
        std::find(initial.id.begin(), initial.id.end(), p.id[i]) - initial.id.begin());
    EXPECT_EQ(p.x[i], initial.x[k]);
    EXPECT_EQ(p.y[i], initial.y[k]);
    EXPECT_EQ(p.vx[i], 0.0);
    EXPECT_EQ(p.vy[i], 0.0);
  }
  EXPECT_EQ(walls, 2u * 250 + 2u * 125);  // every dx / 2 along the tank's edges
  // The front reached the right wall.
  double front = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == ParticleKind::fluid) front = std::max(front, p.x[i]);
  }
  EXPECT_GT(front, 0.45);
}

// Leapfrog balances E = KE + U + E_dissipated + E_wall + E_gravity in the coarse dam break
// to t = 0.1 s (the column half collapsed, alpha = 0.05): max |E(t) - E(0)| < 0.5 % of the
// largest kinetic energy at cfl 0.125, and the error is the integrator's: halving dt from
// cfl 0.25 cuts it by more than 4 (second order). Measured: 6.1e-3 and 5.1e-4 of KE_max.
// With walls.in_density (the walls' share of the density in the internal energy, and the
// pressure term it implies) the same bound holds at cfl 0.125 (measured 2.1e-4).
TEST(Walls, LeapfrogBalancesEnergyWithWallsAndGravity) {
  struct Balance {
    double error, kinetic, gravity_released, wall_max;
  };
  auto balance = [](const char* cfl, bool in_density = false) {
    std::vector<std::string> overrides =
        with(kCoarseDamBreak, {"time.t_end=0.1", std::string("time.cfl=") + cfl});
    if (in_density) overrides.push_back("walls.in_density=true");
    SceneRun run = start(scene_path("dam_break_repulsive"), overrides);
    Simulation& sim = *run.sim;
    const Diagnostics first = sim.diagnostics();
    Balance b{0.0, 0.0, 0.0, 0.0};
    while (sim.time() < 0.1 * (1 - 1e-12)) {
      EXPECT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
      const Diagnostics d = sim.diagnostics();
      b.error = std::max(b.error, std::abs(d.total_energy - first.total_energy));
      b.kinetic = std::max(b.kinetic, d.kinetic_energy);
      b.gravity_released = first.gravity_energy - d.gravity_energy;
      b.wall_max = std::max(b.wall_max, d.wall_energy);
    }
    return b;
  };
  const Balance coarse = balance("0.25"), fine = balance("0.125");
  const Balance with_density = balance("0.125", true);
  std::printf(
      "energy: max |E - E0| = %.3g (cfl 0.25), %.3g (cfl 0.125), %.3g (in_density) of max KE\n",
      coarse.error / coarse.kinetic, fine.error / fine.kinetic,
      with_density.error / with_density.kinetic);
  EXPECT_LT(with_density.error, 5e-3 * with_density.kinetic);
  EXPECT_LT(fine.error, 5e-3 * fine.kinetic);
  EXPECT_LT(fine.error, 0.25 * coarse.error);
  // The balance has real terms: gravity released more than the kinetic energy, and the
  // walls stored some.
  EXPECT_GT(fine.gravity_released, fine.kinetic);
  EXPECT_GT(fine.wall_max, 0.0);
}

/// Mean pressure and depth of the fluid particles, in bins of depth below the free surface.
struct Profile {
  std::vector<double> depth, pressure;
  std::vector<int> count;
};

// The tank at rest (hydrostatic_repulsive.toml) at dx = 4 mm: after t = 0.3 s (about 30 acoustic
// crossings H / c0), the pressure averaged over t = 0.3 .. 0.5 s, in the middle half of
// the tank (away from the side walls' kernel-truncated columns) and in bins one row deep,
// matches rho0 g d (d below the free surface, the top row plus dx / 2):
//  - within 3 % of rho0 g H in every row more than 5 dx above the floor;
//  - within 10 % in the rows 2 .. 5 dx above it, where the pressure zig-zags row by row
//    (the kernel sees the wall's single row of particles, not fluid);
//  - the floor's own row is left out: the wall force, not the pressure, carries it.
// Measured: 1.6 % and 8.8 % (at the scene's dx = 2.5 mm: 2.4 % and 6.2 %). Near the side
// walls the profile is ~3 % steeper; docs/VALIDATION.md "Hydrostatic tank".
TEST(Walls, HydrostaticPressureProfile) {
  SceneRun run = start(scene_path("hydrostatic_repulsive"), {"particles.spacing=0.004"});
  Simulation& sim = *run.sim;
  const double rho0 = run.scene.sim.fluid.rest_density, g = -run.scene.sim.fluid.gravity_y;
  const double dx = run.scene.sim.smoothing_length / run.scene.lattice.h_over_dx, depth = 0.1;
  const double width = run.scene.sim.domain.width;
  // Rows at dx, 2 dx, .. depth - dx above the floor: bin b holds the row b dx below the top.
  const int bins = static_cast<int>(std::lround(depth / dx)) - 1;
  Profile profile{std::vector<double>(bins), std::vector<double>(bins), std::vector<int>(bins)};
  int samples = 0;
  while (sim.time() < 0.5 * (1 - 1e-12)) {
    ASSERT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
    if (sim.time() < 0.3 || sim.step_count() % 20 != 0) continue;
    const Particles& p = sim.particles();
    double top = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == ParticleKind::fluid) top = std::max(top, p.y[i]);
    }
    const double surface = top + 0.5 * dx;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::fluid) continue;
      if (p.x[i] < 0.25 * width || p.x[i] > 0.75 * width) continue;
      const double d = surface - p.y[i];
      const int bin = std::clamp(static_cast<int>(d / dx), 0, bins - 1);
      profile.depth[bin] += d;
      profile.pressure[bin] += p.pressure[i];
      ++profile.count[bin];
    }
    ++samples;
  }
  ASSERT_GT(samples, 50);
  const double scale = rho0 * g * depth;
  double worst_bulk = 0.0, worst_layer = 0.0;
  for (int b = 0; b + 1 < bins; ++b) {  // the last bin is the floor's row
    ASSERT_GT(profile.count[b], 0) << "bin " << b;
    const double d = profile.depth[b] / profile.count[b];
    const double error = std::abs(profile.pressure[b] / profile.count[b] - rho0 * g * d) / scale;
    const bool layer = bins - b <= 5;  // rows 2 .. 5 dx above the floor
    EXPECT_LT(error, layer ? 0.10 : 0.03) << "depth " << d;
    (layer ? worst_layer : worst_bulk) = std::max(layer ? worst_layer : worst_bulk, error);
  }
  std::printf("hydrostatic: worst row %.4f of rho0 g H (bulk), %.4f (floor layer)\n", worst_bulk,
              worst_layer);
}

/// A channel periodic in x (0.1 m), closed in y by a floor and a ceiling of wall particles
/// H = 0.05 m apart, filled with water at rest (40 x 19 particles, dx = 2.5 mm), gravity
/// `g` along -y, started hydrostatic; `extra` is one more scene line for [walls].
struct Channel {
  double fastest = 0.0;        ///< max speed after the first 0.2 s [m/s]
  double final_kinetic = 0.0;  ///< [J per m of depth]
  double momentum_x = 0.0;     ///< max |P_x| over the run
  double centre_shift = 0.0;   ///< |change of the centre of mass's y| [m]
  double closest = 1.0;        ///< min distance of a fluid particle to a wall line [m]
  double row_shift = 0.0;      ///< max |y - y_initial| of a particle [m]
  double mass = 0.0, H = 0.05, r0 = 0.0, dx = 0.0025;
  bool all_exactly_at_rest = true;
};
Channel channel_run(double g, double t_end, const std::string& extra) {
  const fs::path file = write_scene("channel", R"(
[domain]
size = [0.1, 0.05]
periodic_x = true
periodic_y = false
[fluid]
rest_density = 1000.0
eos = "tait"
gamma = 7.0
sound_speed = 7.0              # 10 sqrt(g H), H = 0.05 m
density = "continuity"
initial_density = "hydrostatic"
gravity = [0.0, )" + std::to_string(-g) + R"(]
[fluid.viscosity]
alpha = 0.05
[particles]
spacing = 0.0025
[walls]
sides = ["bottom", "top"]
)" + extra + R"(
[time]
t_end = )" + std::to_string(t_end) + "\n");
  SceneRun run = start(file);
  Simulation& sim = *run.sim;
  Channel c;
  c.r0 = run.scene.sim.walls.cutoff;
  const Particles initial = sim.particles();
  auto centre_y = [](const Particles& p) {
    double m = 0.0, my = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::fluid) continue;
      m += p.mass[i];
      my += p.mass[i] * p.y[i];
    }
    return my / m;
  };
  std::vector<double> y_by_id(initial.size());
  for (std::size_t i = 0; i < initial.size(); ++i)
    y_by_id[initial.id[i]] = initial.y[i];
  while (sim.time() < t_end * (1 - 1e-12)) {
    EXPECT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
    const Diagnostics d = sim.diagnostics();
    if (sim.time() > 0.2) c.fastest = std::max(c.fastest, d.max_speed);
    c.momentum_x = std::max(c.momentum_x, std::abs(d.momentum_x));
    const Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::fluid) continue;
      c.closest = std::min({c.closest, p.y[i], c.H - p.y[i]});
      c.row_shift = std::max(c.row_shift, std::abs(p.y[i] - y_by_id[p.id[i]]));
      c.all_exactly_at_rest = c.all_exactly_at_rest && p.vx[i] == 0.0 && p.vy[i] == 0.0;
    }
  }
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) c.mass += p.mass[i];
  c.final_kinetic = sim.diagnostics().kinetic_energy;
  c.centre_shift = std::abs(centre_y(p) - centre_y(initial));
  return c;
}

// Without gravity the channel at rest is exactly at rest: p(rho0) = 0 (S-16), and every
// fluid particle starts beyond r0 from every wall particle, so no force acts at all over
// 2000 steps: the walls add nothing beyond their cutoff, the closed axis nothing at all.
TEST(Walls, ChannelWithoutGravityIsExactlyAtRest) {
  const Channel c = channel_run(0.0, 0.23, "");
  EXPECT_TRUE(c.all_exactly_at_rest);
  EXPECT_EQ(c.momentum_x, 0.0);
  EXPECT_EQ(c.row_shift, 0.0);
}

// The channel under gravity over 1 s (~8600 steps, ~140 acoustic crossings H / c0). The
// hydrostatic start is the continuum's equilibrium, not the discrete one: the rows next to
// the walls settle within the first 0.2 s. Then, with the walls of S-22 alone:
//  - no leak: every particle stays > 0.5 r0 from the wall lines and in its row
//    (|y - y0| < dx / 2);
//  - at rest: every speed < 10 % of sqrt(g H) after 0.2 s, the final kinetic energy
//    < 5e-4 M g H, and the centre of mass moves < dx / 10;
//  - no drift along the channel: |P_x| < 1e-3 M sqrt(g H) (P_x starts at 0; only the
//    walls' corrugation can change it, through a slow lateral instability of the layered
//    lattice that grows from round-off).
// Measured: 6.8 %, 1.1e-4 M g H, 0.06 dx, 6.5e-5; rows kept to 0.31 dx, closest 0.94 r0.
// With walls.in_density (the walls also in the density and the pressure term) the rows
// next to the walls settle more gently: speeds < 3 % of sqrt(g H), final kinetic energy
// < 5e-5 M g H (measured 1.7 %, 5e-6, 0.03 dx, 1.2e-6).
TEST(Walls, ChannelAtRestStaysAtRest) {
  const double g = 9.81;
  for (const bool in_density : {false, true}) {
    const Channel c = channel_run(g, 1.0, in_density ? "in_density = true" : "");
    const double speed = std::sqrt(g * c.H);
    EXPECT_GT(c.closest, 0.5 * c.r0) << "in_density " << in_density;
    EXPECT_LT(c.row_shift, 0.5 * c.dx) << "in_density " << in_density;
    EXPECT_LT(c.fastest, (in_density ? 0.03 : 0.10) * speed) << "in_density " << in_density;
    EXPECT_LT(c.final_kinetic, (in_density ? 5e-5 : 5e-4) * c.mass * g * c.H)
        << "in_density " << in_density;
    EXPECT_LT(c.centre_shift, 0.1 * c.dx) << "in_density " << in_density;
    EXPECT_LT(c.momentum_x, 1e-3 * c.mass * speed) << "in_density " << in_density;
    std::printf(
        "channel (in_density %d): fastest %.3g sqrt(gH), final KE %.3g M g H, centre moved "
        "%.3g dx, max |P_x| %.3g M sqrt(gH), closest %.3g r0, row shift %.3g dx\n",
        in_density, c.fastest / speed, c.final_kinetic / (c.mass * g * c.H), c.centre_shift / c.dx,
        c.momentum_x / (c.mass * speed), c.closest / c.r0, c.row_shift / c.dx);
  }
}

// Walls keep the force pass a gather: the dam break is bitwise the same on 1 and 2 threads.
TEST(Walls, SameBitsOnOneAndTwoThreads) {
  auto run = [](int threads) {
    SceneRun r = start(scene_path("dam_break_repulsive"), kCoarseDamBreak, threads);
    for (int k = 0; k < 40; ++k)
      EXPECT_EQ(r.sim->step(), StepStatus::ok);
    return r.sim->particles();
  };
  const Particles one = run(1), two = run(2);
  EXPECT_EQ(one.id, two.id);
  for (const auto member : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy,
                            &Particles::density, &Particles::ax, &Particles::ay}) {
    const auto& a = one.*member;
    const auto& b = two.*member;
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  }
}

}  // namespace
}  // namespace sph

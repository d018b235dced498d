// Generalised walls (Adami, Hu & Adams 2012; WallModel::generalised): where their particles
// go and which side each belongs to, the inverse equation of state they use, the scene keys
// and their errors, and the physics they must give: a tank at rest holds p = rho0 g d with
// the water at rest and no gap at the walls, Poiseuille and Couette flows follow their
// exact solutions (no-slip, a sliding wall), a free-slip wall exerts no drag, and the
// total energy, with the walls' work counted, stays a check of the time integration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene_run.hpp"
#include "sph/eos.hpp"
#include "sph/simulation.hpp"
#include "sph/walls.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;

using testing::scene_path;
using testing::SceneRun;

fs::path write_scene(const std::string& name, const std::string& text) {
  return testing::write_scene("sph_generalised_walls_test", name, text);
}

/// A scene started on 2 threads (the walls' gathers run in parallel).
SceneRun start(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  return testing::start(file, overrides, 2);
}

void run_to(Simulation& sim, double t) {
  while (sim.time() < t - 1e-12)
    ASSERT_EQ(sim.step(), StepStatus::ok) << sim.divergence_reason();
}

std::string scene_error(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  try {
    (void)scene::load_scene(file, overrides);
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// Layout.

// The lattice continued beyond the walled edges: `layers` rows of columns + corner blocks
// where both edges of a corner have walls, none inside the box, each at a site (i + 1/2) dx.
TEST(GeneralisedWalls, ParticlesContinueTheLatticeBeyondTheWalledEdges) {
  const Domain box{.width = 1.0, .height = 0.5, .periodic_x = false, .periodic_y = false};
  LatticeParams params;
  params.spacing = 0.1;
  const LatticeLayout lattice = lattice_layout(box, params);  // 10 x 5 sites
  WallLayout layout;
  layout.left = layout.right = layout.bottom = true;  // an open top
  const auto points = generalised_wall_points(box, layout, lattice, 3);
  // Bottom: 3 rows of 10 + 2 x 3 corner columns = 48; left and right: 3 columns of 5 each.
  EXPECT_EQ(points.size(), 3u * (10 + 6) + 2u * 3 * 5);
  for (const auto& [x, y] : points) {
    EXPECT_FALSE(x > 0.0 && x < 1.0 && y > 0.0 && y < 0.5) << x << ", " << y;
    EXPECT_LE(y, 0.5) << "no wall above the open top";
    EXPECT_GE(x, -0.3);
    EXPECT_GE(y, -0.3);
    // On the lattice: (i + 1/2) dx.
    EXPECT_NEAR(std::remainder(x - 0.05, 0.1), 0.0, 1e-12);
    EXPECT_NEAR(std::remainder(y - 0.05, 0.1), 0.0, 1e-12);
  }
  EXPECT_THROW(generalised_wall_points(box, layout, lattice, 0), std::invalid_argument);
  layout.segments.push_back({0.2, 0.1, 0.4, 0.1});
  EXPECT_THROW(generalised_wall_points(box, layout, lattice, 3), std::invalid_argument);
}

// Rows a little closer than columns (0.25 / 63 against 0.5 / 125): the layers count from the
// smaller step, so that they cover the support along both axes, and the thickness from the
// larger, so that every wall particle lies within it (the core refuses one beyond).
TEST(GeneralisedWalls, LayersCoverTheSupportWhenTheStepsDiffer) {
  const fs::path file = write_scene("steps", R"(
[domain]
size = [0.5, 0.25]
periodic_x = false
periodic_y = false
[particles]
spacing = 0.004
[walls]
model = "generalised"
sides = ["left", "right", "bottom", "top"]
)");
  scene::Scene scene = scene::load_scene(file);
  const double h = scene.sim.smoothing_length;
  const double step_y = 0.25 / 63;
  EXPECT_GE(scene.wall_layers * step_y, 2.0 * h);
  const Particles particles = scene::make_particles(scene);
  EXPECT_NO_THROW(Simulation(scene.sim, particles));
}

TEST(GeneralisedWalls, SideAndVelocityOfAWallParticle) {
  const Domain box{.width = 1.0, .height = 1.0, .periodic_x = false, .periodic_y = false};
  WallParams walls;
  walls.model = WallModel::generalised;
  walls.side_speed = {0.1, 0.2, 0.3, 1.0};  // left, right, bottom, top
  EXPECT_EQ(wall_side(box, -0.05, 0.5), WallSide::left);
  EXPECT_EQ(wall_side(box, 1.05, 0.5), WallSide::right);
  EXPECT_EQ(wall_side(box, 0.5, -0.05), WallSide::bottom);
  EXPECT_EQ(wall_side(box, 0.5, 1.05), WallSide::top);
  // The corners belong to the bottom and the top: a lid spans them.
  EXPECT_EQ(wall_side(box, -0.05, 1.05), WallSide::top);
  EXPECT_EQ(wall_side(box, 1.05, -0.05), WallSide::bottom);
  EXPECT_EQ(wall_velocity(box, walls, 0.5, 1.05), (std::array<double, 2>{1.0, 0.0}));
  EXPECT_EQ(wall_velocity(box, walls, -0.05, 0.5), (std::array<double, 2>{0.0, 0.1}));
  EXPECT_EQ(wall_velocity(box, walls, 1.05, 1.05), (std::array<double, 2>{1.0, 0.0}));
}

// rho(p(rho)) = rho for both equations of state, to rounding (the walls' density, Adami et
// al. 2012 eq. 28); NaN where no density has the pressure.
TEST(GeneralisedWalls, InverseEquationOfState) {
  for (const EquationOfState kind : {EquationOfState::isothermal, EquationOfState::tait}) {
    FluidParams fluid;
    fluid.eos = kind;
    fluid.rest_density = 1000.0;
    fluid.sound_speed = 20.0;
    fluid.gamma = kind == EquationOfState::tait ? 7.0 : 1.0;
    const EquationOfStateModel eos(fluid);
    for (const double rho : {600.0, 990.0, 1000.0, 1011.0, 1400.0}) {
      EXPECT_NEAR(eos.density(eos.pressure(rho)), rho, 1e-12 * rho) << to_string(kind);
    }
    EXPECT_TRUE(std::isnan(eos.density(kind == EquationOfState::tait ? -1e9 : -1.0)));
  }
}

// ---------------------------------------------------------------------------------------------
// Scene keys and their errors.

const std::string kChannel = R"(
[domain]
size = [0.3, 1.0]
periodic_x = true
periodic_y = false
[particles]
kernel = "wendland_c2"
spacing = 0.025
h_over_dx = 2.0
[walls]
model = "generalised"
sides = ["bottom", "top"]
)";

TEST(GeneralisedWalls, SceneKeys) {
  const auto scene = scene::load_scene(
      write_scene("keys", kChannel + "free_slip = [\"bottom\"]\ntop_speed = 2.5\nlayers = 5\n"));
  EXPECT_TRUE(scene.sim.walls.generalised());
  EXPECT_FALSE(scene.sim.walls.no_slip[static_cast<std::size_t>(WallSide::bottom)]);
  EXPECT_TRUE(scene.sim.walls.no_slip[static_cast<std::size_t>(WallSide::top)]);
  EXPECT_EQ(scene.sim.walls.side_speed[static_cast<std::size_t>(WallSide::top)], 2.5);
  EXPECT_EQ(scene.wall_layers, 5);
  EXPECT_NEAR(scene.sim.walls.thickness, 5 * 0.025, 1e-12);
  // The default: as many layers as the support 2h = 4 dx needs.
  const auto plain = scene::load_scene(write_scene("default_layers", kChannel));
  EXPECT_EQ(plain.wall_layers, 4);
  // The resolved scene reads back to the same walls.
  const auto again = scene::parse_scene(scene::to_toml(scene), "resolved.toml");
  EXPECT_EQ(again.sim.walls.no_slip, scene.sim.walls.no_slip);
  EXPECT_EQ(again.sim.walls.side_speed, scene.sim.walls.side_speed);
  EXPECT_EQ(again.wall_layers, 5);
  // The particles: 12 x 40 fluid, 2 x 4 layers of 12 wall particles, outside the box.
  scene::Scene copy = plain;
  const Particles particles = scene::make_particles(copy);
  const auto walls = static_cast<std::size_t>(
      std::count(particles.kind.begin(), particles.kind.end(), ParticleKind::wall));
  EXPECT_EQ(particles.size() - walls, 12u * 40);
  EXPECT_EQ(walls, 2u * 4 * 12);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const bool inside = particles.y[i] > 0.0 && particles.y[i] < 1.0;
    EXPECT_EQ(inside, particles.kind[i] == ParticleKind::fluid) << particles.y[i];
  }
}

TEST(GeneralisedWalls, SceneErrorsNameTheKey) {
  auto error = [](const std::string& name, const std::string& text) {
    return scene_error(write_scene(name, text));
  };
  const std::string thin = error("thin", kChannel + "layers = 3\n");
  EXPECT_NE(thin.find(":13:10: key 'walls.layers': 3 layers of dx = 0.025 are too thin for "
                      "the kernel"),
            std::string::npos)
      << thin;
  const std::string lattice =
      scene_error(write_scene("lattice", kChannel), {"particles.lattice=\"hex\""});
  EXPECT_NE(lattice.find("generalised walls continue a square lattice"), std::string::npos)
      << lattice;
  const std::string repulsive = error("repulsive", kChannel + "strength = 1.0\n");
  EXPECT_NE(repulsive.find("key 'walls.strength': applies to walls.model = \"repulsive\" only"),
            std::string::npos)
      << repulsive;
  const std::string segments = error("segments", kChannel + "segments = [[0.1, 0.2, 0.2, 0.2]]\n");
  EXPECT_NE(segments.find("key 'walls.segments': generalised walls lie along the box's edges"),
            std::string::npos)
      << segments;
  const std::string other = error("other", R"(
[domain]
periodic_y = false
[walls]
sides = ["bottom", "top"]
top_speed = 1.0
)");
  EXPECT_NE(other.find("key 'walls.top_speed': applies to walls.model = \"generalised\" only"),
            std::string::npos)
      << other;
}

// ---------------------------------------------------------------------------------------------
// Physics.

// The tank at rest (hydrostatic.toml at dx = 5 mm, to t = 0.25 s): mean |p - rho0 g d|
// over the particles deeper than 0.2 H below 0.4 % of rho0 g H (measured 0.25 %), every speed
// below 0.2 % of sqrt(g H) (0.09 %), d below the free surface dx/2 above the top row, and
// the rows next to the walls stay dx/2 from them (no gap: within 0.1 dx).
TEST(GeneralisedWalls, HydrostaticTankHoldsItsPressureWithoutAGap) {
  SceneRun run = start(scene_path("hydrostatic"), {"particles.spacing=0.005"});
  run_to(*run.sim, 0.25);
  const Particles& p = run.sim->particles();
  const double dx = 0.005, H = 0.1, g = 9.81, rho0 = 1000.0;
  double top = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == ParticleKind::fluid) top = std::max(top, p.y[i]);
  const double surface = top + 0.5 * dx;
  double error = 0.0, fastest = 0.0, lowest = 1.0, leftmost = 1.0, rightmost = 0.0;
  int deep = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    fastest = std::max(fastest, std::hypot(p.vx[i], p.vy[i]));
    lowest = std::min(lowest, p.y[i]);
    leftmost = std::min(leftmost, p.x[i]);
    rightmost = std::max(rightmost, p.x[i]);
    const double depth = surface - p.y[i];
    if (depth < 0.2 * H) continue;
    error += std::abs(p.pressure[i] - rho0 * g * depth);
    ++deep;
  }
  error /= deep * rho0 * g * H;
  EXPECT_LT(error, 0.004);
  EXPECT_LT(fastest, 0.002 * std::sqrt(g * H));
  EXPECT_NEAR(lowest, 0.5 * dx, 0.1 * dx);
  EXPECT_NEAR(leftmost, 0.5 * dx, 0.1 * dx);
  EXPECT_NEAR(rightmost, 0.2 - 0.5 * dx, 0.1 * dx);
  std::printf("tank: mean |p - rho0 g d| %.3f %% of rho0 g H, fastest %.3f %% of sqrt(g H)\n",
              100 * error, 100 * fastest / std::sqrt(g * H));
}

// The walls' pressure continues the hydrostatic column into them: Adami et al. (2012) eq.
// 27's body-force term g . sum_f rho_f (r_w - r_f) W_wf adds, to the Shepard average of the
// fluid's pressures, the weight of the column between each wall particle and the fluid
// around it, so that p_w = rho0 g d_w (METHOD-NEXT.md "Generalised wall boundary"). Then a
// tank started hydrostatic (hydrostatic.toml at dx = 5 mm, continuity density p = rho0 g d)
// is in balance from its first evaluation: every fluid particle deeper than the kernel's
// support 2h below the free surface has -grad p / rho + g = 0, to 3 % of g (measured 0.59 %,
// the walls' Shepard sums and the lattice's kernel moment; without the term the rows next
// to the floor accelerate at up to 56 % of g). With g turned toward the left wall (the tank
// filled to x < 0.1 from floor to lid) its x component does the same (measured 0.59 %).
TEST(GeneralisedWalls, WallPressureCarriesTheHydrostaticColumn) {
  struct Case {
    std::vector<std::string> overrides;
    double gx, gy;
  };
  const double g = 9.81, h = 2.0 * 0.005;
  for (const Case& c : {Case{{"particles.spacing=0.005"}, 0.0, -g},
                        Case{{"particles.spacing=0.005", "fluid.gravity=[-9.81, 0.0]",
                              "particles.fill=\"x < 0.1\""},
                             -g,
                             0.0}}) {
    SceneRun run = start(scene_path("hydrostatic"), c.overrides);
    const Particles& p = run.sim->particles();
    // Height against g, and the free surface dx/2 above the highest particle.
    auto height = [&](std::size_t i) { return -(c.gx * p.x[i] + c.gy * p.y[i]) / g; };
    double top = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid) top = std::max(top, height(i));
    const double surface = top + 0.5 * 0.005;
    double worst = 0.0;
    int checked = 0, near_floor = 0;
    double floor_height = 1e300;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == ParticleKind::fluid) floor_height = std::min(floor_height, height(i));
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::fluid || surface - height(i) < 2.0 * h) continue;
      worst = std::max(worst, std::hypot(p.ax[i], p.ay[i]));
      ++checked;
      if (height(i) - floor_height < 2.0 * h) ++near_floor;
    }
    EXPECT_GT(near_floor, 80);  // 4 rows (2h) of 40 or 24 particles
    EXPECT_LT(worst, 0.03 * g) << "g = (" << c.gx << ", " << c.gy << ")";
    std::printf("tank, g = (%.2f, %.2f): %d particles, largest |a| %.3f %% of g\n", c.gx, c.gy,
                checked, 100 * worst / g);
  }
}

/// The exact transient of Poiseuille flow from rest (Morris, Fox & Zhu 1997 eq. 26, y from
/// the bottom wall, channel width L, body force F, viscosity nu).
double poiseuille(double y, double t, double F, double nu, double L) {
  double u = F / (2.0 * nu) * y * (L - y);
  for (int n = 0; n < 200; ++n) {
    const double k = 2 * n + 1;
    u -= 4.0 * F * L * L / (nu * std::pow(M_PI * k, 3)) * std::sin(k * M_PI * y / L) *
         std::exp(-k * k * M_PI * M_PI * nu * t / (L * L));
  }
  return u;
}

// poiseuille.toml (u_max = 1): every particle's u within 2 % of u_max of the transient at
// t = 0.25, 0.5, 1 (measured 0.31 .. 0.41 %) and within 1 % at the steady t_end (0.42 %);
// v stays below 0.1 % of u_max; the total energy, with the body force's and the walls'
// work counted (dissipated_energy), stays within 1e-4 of the final kinetic energy.
TEST(GeneralisedWalls, PoiseuilleFlowFollowsTheTransientToTheSteadyProfile) {
  SceneRun run = start(scene_path("poiseuille"));
  const double F = 2.0, nu = 0.25, L = 1.0, umax = F * L * L / (8.0 * nu);
  const double e0 = run.sim->diagnostics().total_energy;
  for (const double t : {0.25, 0.5, 1.0, 3.0}) {
    run_to(*run.sim, t);
    const Particles& p = run.sim->particles();
    double worst = 0.0, cross = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::fluid) continue;
      worst = std::max(worst, std::abs(p.vx[i] - poiseuille(p.y[i], t, F, nu, L)));
      cross = std::max(cross, std::abs(p.vy[i]));
    }
    EXPECT_LT(worst, (t < 3.0 ? 0.02 : 0.01) * umax) << "t = " << t;
    EXPECT_LT(cross, 1e-3 * umax) << "t = " << t;
    std::printf("poiseuille t = %.2f: max |u - exact| = %.3f %% of u_max\n", t, 100 * worst / umax);
  }
  const Diagnostics d = run.sim->diagnostics();
  EXPECT_NEAR(d.total_energy, e0, 1e-4 * d.kinetic_energy);
}

// Couette flow: the top wall slides at U, the bottom one rests, no body force; the steady
// profile is u = U y / L (to 1 % of U), the lid dragging the fluid through the no-slip
// ghost velocities 2 U - <u>.
TEST(GeneralisedWalls, SlidingWallDrivesCouetteFlow) {
  const fs::path file = write_scene("couette", kChannel + R"(top_speed = 1.0
[fluid]
sound_speed = 10.0
background_pressure = 100.0
[fluid.viscosity]
nu = 0.25
nu_eta2 = 0.001
[time]
t_end = 2.5
)");
  SceneRun run = start(file);
  run_to(*run.sim, 2.5);  // the slowest mode decays as e^(-pi^2 nu t / L^2): 2e-3 by now
  const Particles& p = run.sim->particles();
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == ParticleKind::fluid) worst = std::max(worst, std::abs(p.vx[i] - p.y[i]));
  }
  EXPECT_LT(worst, 0.01);
  std::printf("couette: max |u - U y / L| = %.4f U\n", worst);
}

// Water sloshing in the tank (hydrostatic.toml at dx = 5 mm, u = 0.2 sin(pi x / W)
// at t = 0, to t = 0.1 s): the walls' work and the artificial viscosity's heat are counted in
// the dissipated energy, so the total energy's largest change is the time integration's
// error: below 1e-3 KE0 at cfl 0.25 (measured 2.5e-4) and at least 4 times smaller at cfl
// 0.125 (measured 21 times).
TEST(GeneralisedWalls, EnergyBalanceIsTheIntegratorsError) {
  auto drift = [](const std::string& cfl) {
    SceneRun run =
        start(scene_path("hydrostatic"),
              {"particles.spacing=0.005", "initial.u=\"0.2*sin(pi*x/0.2)\"", "time.cfl=" + cfl});
    const Diagnostics d0 = run.sim->diagnostics();
    double worst = 0.0;
    while (run.sim->time() < 0.1 - 1e-12) {
      EXPECT_EQ(run.sim->step(), StepStatus::ok) << run.sim->divergence_reason();
      if (run.sim->step_count() % 5 != 0) continue;  // every 5th step: the test's cost
      worst = std::max(worst, std::abs(run.sim->diagnostics().total_energy - d0.total_energy));
    }
    return worst / d0.kinetic_energy;
  };
  const double coarse = drift("0.25"), fine = drift("0.125");
  EXPECT_LT(coarse, 1e-3);
  EXPECT_LT(fine, coarse / 4.0);
  std::printf("energy: max |E - E0| / KE0 = %.3g (cfl 0.25), %.3g (cfl 0.125)\n", coarse, fine);
}

// A free-slip wall has no viscous interaction: a uniform stream along a channel whose walls
// are both free-slip keeps its speed (to 1e-6 relative), while no-slip walls brake it.
TEST(GeneralisedWalls, FreeSlipWallsExertNoDrag) {
  auto mean_speed = [](const std::string& slip) {
    const fs::path file =
        write_scene(slip.empty() ? "stream_no_slip" : "stream_free_slip", kChannel + slip + R"(
[fluid]
sound_speed = 10.0
background_pressure = 100.0
[fluid.viscosity]
nu = 0.25
[initial]
u = "1"
[time]
t_end = 0.2
)");
    SceneRun run = start(file);
    run_to(*run.sim, 0.2);
    return run.sim->diagnostics().momentum_x;
  };
  const double free = mean_speed("free_slip = [\"bottom\", \"top\"]\n");
  const double sticky = mean_speed("");
  SceneRun reference = start(write_scene("stream_reference", kChannel + "[initial]\nu = \"1\"\n"));
  const double p0 = reference.sim->diagnostics().momentum_x;
  EXPECT_NEAR(free, p0, 1e-6 * p0);
  EXPECT_LT(sticky, 0.9 * p0);
}

}  // namespace
}  // namespace sph

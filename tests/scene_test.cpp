// Tests of the scene library (src/scene): the shipped scenes load, the defaults are the
// documented ones (docs/SCENES.md), --set overrides go through the same checks as the file,
// to_toml() round-trips, and every kind of error names the file, line and key.

#include "scene/scene.hpp"

#include "shipped_scenes.hpp"
#include "sph/eos.hpp"
#include "sph/simulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace {

using sph::scene::Scene;
using sph::scene::SceneError;

std::filesystem::path scene_path(const std::string& name) {
  return std::filesystem::path(SPH_SOURCE_DIR) / "assets" / "scenes" / (name + ".toml");
}

/// A fresh directory for this test binary's files.
std::filesystem::path temp_dir() {
  static const std::filesystem::path dir = [] {
    auto path = std::filesystem::path(testing::TempDir()) / "sph_scene_test";
    std::filesystem::create_directories(path);
    return path;
  }();
  return dir;
}

std::filesystem::path write_file(const std::string& name, const std::string& content) {
  const auto path = temp_dir() / name;
  std::ofstream(path) << content;
  return path;
}

/// The message of the SceneError that loading `file` throws, or "" if it loads.
std::string load_error(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides = {}) {
  try {
    sph::scene::load_scene(file, overrides);
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

/// Field-by-field equality of everything a scene file sets (not `source`).
void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.sim.domain.width, b.sim.domain.width);
  EXPECT_EQ(a.sim.domain.height, b.sim.domain.height);
  EXPECT_EQ(a.sim.fluid.rest_density, b.sim.fluid.rest_density);
  EXPECT_EQ(a.sim.fluid.eos, b.sim.fluid.eos);
  EXPECT_EQ(a.sim.fluid.sound_speed, b.sim.fluid.sound_speed);
  EXPECT_EQ(a.sim.fluid.gamma, b.sim.fluid.gamma);
  EXPECT_EQ(a.sim.fluid.density, b.sim.fluid.density);
  EXPECT_EQ(a.sim.fluid.background_pressure, b.sim.fluid.background_pressure);
  EXPECT_EQ(a.sim.fluid.viscosity.alpha, b.sim.fluid.viscosity.alpha);
  EXPECT_EQ(a.sim.fluid.viscosity.beta, b.sim.fluid.viscosity.beta);
  EXPECT_EQ(a.sim.fluid.viscosity.eta2, b.sim.fluid.viscosity.eta2);
  EXPECT_EQ(a.sim.fluid.viscosity.kinematic, b.sim.fluid.viscosity.kinematic);
  EXPECT_EQ(a.sim.fluid.viscosity.laminar_eta2, b.sim.fluid.viscosity.laminar_eta2);
  EXPECT_EQ(a.sim.time.integrator, b.sim.time.integrator);
  EXPECT_EQ(a.sim.time.cfl, b.sim.time.cfl);
  EXPECT_EQ(a.sim.time.adaptive, b.sim.time.adaptive);
  EXPECT_EQ(a.sim.time.force_factor, b.sim.time.force_factor);
  EXPECT_EQ(a.sim.time.t_end, b.sim.time.t_end);
  EXPECT_EQ(a.sim.divergence.max_density_deviation, b.sim.divergence.max_density_deviation);
  EXPECT_EQ(a.sim.shifting.coefficient, b.sim.shifting.coefficient);
  EXPECT_EQ(a.sim.shifting.anti_clumping, b.sim.shifting.anti_clumping);
  EXPECT_EQ(a.sim.shifting.anti_clumping_exponent, b.sim.shifting.anti_clumping_exponent);
  EXPECT_EQ(a.sim.shifting.max_shift, b.sim.shifting.max_shift);
  EXPECT_EQ(a.sim.shifting.correct_velocity, b.sim.shifting.correct_velocity);
  EXPECT_EQ(a.sim.smoothing_length, b.sim.smoothing_length);
  EXPECT_EQ(a.lattice.lattice, b.lattice.lattice);
  EXPECT_EQ(a.lattice.spacing, b.lattice.spacing);
  EXPECT_EQ(a.lattice.h_over_dx, b.lattice.h_over_dx);
  EXPECT_EQ(a.lattice.jitter, b.lattice.jitter);
  EXPECT_EQ(a.lattice.seed, b.lattice.seed);
  EXPECT_EQ(a.fill, b.fill);
  EXPECT_EQ(a.velocity_u, b.velocity_u);
  EXPECT_EQ(a.velocity_v, b.velocity_v);
  EXPECT_EQ(a.output.csv_every, b.output.csv_every);
  EXPECT_EQ(a.output.dump_every, b.output.dump_every);
  EXPECT_EQ(a.output.fps, b.output.fps);
  EXPECT_EQ(a.output.color, b.output.color);
  EXPECT_EQ(a.output.mode, b.output.mode);
  EXPECT_EQ(a.output.width, b.output.width);
  EXPECT_EQ(a.output.height, b.output.height);
  EXPECT_EQ(a.output.has_color_range, b.output.has_color_range);
  if (a.output.has_color_range && b.output.has_color_range) {
    EXPECT_EQ(a.output.color_min, b.output.color_min);
    EXPECT_EQ(a.output.color_max, b.output.color_max);
  }
  EXPECT_EQ(a.output.color_range_symmetric, b.output.color_range_symmetric);
  if (a.output.color_range_symmetric) {
    EXPECT_EQ(a.output.color_centre, b.output.color_centre);
  }
  EXPECT_EQ(a.output.units, b.output.units);
  EXPECT_EQ(a.output.arrows, b.output.arrows);
  EXPECT_EQ(a.output.dye, b.output.dye);
  EXPECT_EQ(a.output.colormap, b.output.colormap);
  EXPECT_EQ(a.output.video, b.output.video);
  EXPECT_EQ(a.output.video_name, b.output.video_name);
}

const std::vector<std::string> shipped_scenes = sph_test::shipped_scene_names();

// The list the parameterised tests below run on is not empty (a renamed folder would
// otherwise leave them with nothing to test), and holds the scenes other tests load.
TEST(ShippedScenes, FolderIsNotEmpty) {
  ASSERT_FALSE(shipped_scenes.empty()) << sph_test::scenes_folder();
  for (const char* name : {"taylor_green", "standing_wave", "random_flow", "shear_layer"}) {
    EXPECT_NE(std::find(shipped_scenes.begin(), shipped_scenes.end(), name), shipped_scenes.end())
        << name;
  }
}

// ---------------------------------------------------------------------------------------------
// Shipped scenes

class ShippedScene : public testing::TestWithParam<std::string> {};

TEST_P(ShippedScene, LoadsWithItsName) {
  const Scene scene = sph::scene::load_scene(scene_path(GetParam()));
  EXPECT_EQ(scene.name, GetParam());
  EXPECT_FALSE(scene.description.empty());
  EXPECT_EQ(scene.source, scene_path(GetParam()));
  // The assignment's fluid in the periodic box: no artificial viscosity, and isothermal (the
  // wall scenes, with a closed axis, choose their own; a physical viscosity is the fluid's,
  // as in taylor_green_viscous).
  if (scene.sim.domain.periodic_x && scene.sim.domain.periodic_y) {
    EXPECT_FALSE(scene.sim.fluid.viscosity.artificial());
    EXPECT_EQ(scene.sim.fluid.eos, sph::EquationOfState::isothermal);
  }
}

TEST_P(ShippedScene, RoundTripsThroughToToml) {
  const Scene scene = sph::scene::load_scene(scene_path(GetParam()));
  const std::string text = sph::scene::to_toml(scene);
  const Scene again = sph::scene::load_scene(write_file(GetParam() + "_resolved.toml", text));
  expect_same_scene(scene, again);
  EXPECT_EQ(sph::scene::to_toml(again), text);
}

// What load_scene accepts, the core must accept: the particles start a Simulation.
TEST_P(ShippedScene, StartsASimulation) {
  Scene scene = sph::scene::load_scene(scene_path(GetParam()));
  sph::Particles particles = sph::scene::make_particles(scene);
  ASSERT_GT(particles.size(), 0u);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    ASSERT_TRUE(std::isfinite(particles.vx[i]) && std::isfinite(particles.vy[i])) << i;
  }
  const std::size_t count = particles.size();
  const sph::Simulation simulation(scene.sim, std::move(particles));
  EXPECT_EQ(simulation.particles().size(), count);
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedScene, testing::ValuesIn(shipped_scenes),
                         [](const auto& param_info) { return param_info.param; });

// The default scene stays the assignment's case (inviscid, periodic, no walls, no gravity,
// (S-15) at Mach 0.1) and runs the method its comments justify, delta+-SPH: shifting A = 3
// (R = 1) with the Wendland C2 kernel at h/dx = 2 on a hex lattice jittered by 0.05 dx, and
// continuity density with Antuono et al.'s diffusion, started from the exact pressure.
TEST(TaylorGreen, DefaultSceneIsTheAssignmentsCaseWithTheRecommendedMethod) {
  const Scene scene = sph::scene::load_scene(scene_path("taylor_green"));
  EXPECT_TRUE(scene.sim.domain.periodic_x && scene.sim.domain.periodic_y);
  EXPECT_FALSE(scene.sim.fluid.has_gravity());
  EXPECT_FALSE(scene.sim.fluid.viscosity.active());
  EXPECT_FALSE(scene.walls.left || scene.walls.right || scene.walls.bottom || scene.walls.top);
  EXPECT_TRUE(scene.walls.segments.empty() && scene.wall_region.empty());
  EXPECT_EQ(scene.sim.fluid.eos, sph::EquationOfState::isothermal);
  EXPECT_EQ(scene.sim.fluid.sound_speed, 10.0);  // Mach 0.1 for U = 1
  EXPECT_EQ(scene.sim.kernel, sph::KernelKind::wendland_c2);
  EXPECT_EQ(scene.sim.shifting.coefficient, 3.0);
  EXPECT_EQ(scene.lattice.h_over_dx, 2.0);
  EXPECT_EQ(scene.lattice.jitter, 0.05);
  EXPECT_EQ(scene.sim.shifting.anti_clumping, 1.0);
  EXPECT_EQ(scene.sim.fluid.density, sph::DensityMethod::continuity);
  EXPECT_EQ(scene.sim.fluid.diffusion.form, sph::DensityDiffusion::antuono);
  EXPECT_EQ(scene.sim.fluid.diffusion.delta, 0.1);
  // The initial density of the exact pressure: rho0 - (rho0 U^2 / (4 c^2)) (cos 4 pi x +
  // cos 4 pi y), isothermal with gamma = 1, U = 1, c = 10.
  ASSERT_EQ(scene.sim.fluid.initial_density, sph::InitialDensity::given);
  Scene copy = scene;
  const sph::Particles particles = sph::scene::make_particles(copy);
  const double pi = std::numbers::pi;
  for (std::size_t i = 0; i < particles.size(); i += 97) {
    const double x = particles.x[i], y = particles.y[i];
    EXPECT_NEAR(particles.density[i], 1.0 - (std::cos(4 * pi * x) + std::cos(4 * pi * y)) / 400.0,
                1e-15);
  }
}

// The assignment's plain method, with the values its comments justify.
TEST(TaylorGreen, HasTheDocumentedSettings) {
  const Scene scene = sph::scene::load_scene(scene_path("taylor_green_plain"));
  EXPECT_EQ(scene.sim.domain.width, 1.0);
  EXPECT_EQ(scene.sim.domain.height, 1.0);
  EXPECT_EQ(scene.sim.fluid.sound_speed, 10.0);
  EXPECT_EQ(scene.sim.fluid.gamma, 1.0);
  EXPECT_EQ(scene.lattice.spacing, 0.02);
  EXPECT_EQ(scene.lattice.lattice, sph::Lattice::hex);
  EXPECT_EQ(scene.lattice.h_over_dx, 1.5);
  EXPECT_EQ(scene.sim.fluid.background_pressure, 100.0);  // c^2 rho0 / gamma
  EXPECT_EQ(scene.sim.time.integrator, sph::Integrator::leapfrog);
  EXPECT_EQ(scene.sim.time.cfl, 0.25);
  EXPECT_EQ(scene.sim.time.t_end, 2.0);
  EXPECT_EQ(scene.output.color, "speed");
  EXPECT_EQ(scene.output.fps, 30.0);
  // load_scene sets h from the fitted lattice: 50 columns of exactly 0.02.
  EXPECT_NEAR(scene.sim.smoothing_length, 0.03, 1e-15);
}

// The velocity of every particle is the Taylor-Green field at its site, which is the
// centre of a cell of the 50 x 50 lattice (the square lattice, h/dx = 1.3, for round sites).
// taylor_green_shifted.toml: the settings its comments (and docs/NUMERICS.md) justify.
TEST(TaylorGreen, ShiftedHasTheDocumentedSettings) {
  const Scene scene = sph::scene::load_scene(scene_path("taylor_green_shifted"));
  EXPECT_EQ(scene.sim.shifting.coefficient, 3.0);
  EXPECT_TRUE(scene.sim.shifting.correct_velocity);
  EXPECT_EQ(scene.lattice.lattice, sph::Lattice::hex);
  EXPECT_EQ(scene.lattice.h_over_dx, 2.0);
  EXPECT_EQ(scene.lattice.jitter, 0.05);
  EXPECT_EQ(scene.sim.fluid.background_pressure, 100.0);
  EXPECT_EQ(scene.sim.fluid.density, sph::DensityMethod::summation);
}

TEST(TaylorGreen, MakeParticlesLaysTheVortexField) {
  Scene scene = sph::scene::load_scene(scene_path("taylor_green_plain"),
                                       {"particles.lattice=square", "particles.h_over_dx=1.3"});
  scene.sim.smoothing_length = 0.0;
  const sph::Particles particles = sph::scene::make_particles(scene);
  ASSERT_EQ(particles.size(), 2500u);
  EXPECT_NEAR(scene.sim.smoothing_length, 0.026, 1e-15);
  const double two_pi = 2.0 * std::numbers::pi;
  bool found_site = false;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double x = particles.x[i], y = particles.y[i];
    EXPECT_NEAR(particles.vx[i], -std::cos(two_pi * x) * std::sin(two_pi * y), 1e-12);
    EXPECT_NEAR(particles.vy[i], std::sin(two_pi * x) * std::cos(two_pi * y), 1e-12);
    // The site (0.01, 0.27) has u = -cos(0.02 pi) sin(0.54 pi).
    if (std::abs(x - 0.01) < 1e-12 && std::abs(y - 0.27) < 1e-12) {
      found_site = true;
      EXPECT_NEAR(particles.vx[i],
                  -std::cos(0.02 * std::numbers::pi) * std::sin(0.54 * std::numbers::pi), 1e-12);
    }
  }
  EXPECT_TRUE(found_site);
}

// Hex rows are sqrt(3)/2 dx apart, rounded to an even count: 2 round(1 / (2 * 0.01732)) = 58.
TEST(MakeParticles, HexLatticeHasAnEvenRowCount) {
  Scene scene = sph::scene::load_scene(scene_path("taylor_green"), {"particles.lattice=hex"});
  EXPECT_EQ(sph::scene::make_particles(scene).size(), 50u * 58u);
}

// The box >= 6h check is the core's own: a box just wide enough starts a Simulation, one
// just too narrow is refused at load time (spacing 0.01, h = 0.013, 6h = 0.078).
TEST(MakeParticles, BoxAtTheSixHLimit) {
  Scene scene = sph::scene::load_scene(scene_path("standing_wave"),
                                       {"domain.size=[1.0, 0.08]", "particles.h_over_dx=1.3"});
  const sph::Simulation simulation(scene.sim, sph::scene::make_particles(scene));
  EXPECT_EQ(simulation.particles().size(), 800u);
  EXPECT_NE(load_error(scene_path("standing_wave"),
                       {"domain.size=[1.0, 0.07]", "particles.h_over_dx=1.3"})
                .find("smaller than 6h = 0.078"),
            std::string::npos);
}

TEST(MakeParticles, FillSelectsPartOfTheBox) {
  // Shifting off: a half-filled box has a free surface, where it is refused.
  Scene scene = sph::scene::load_scene(
      scene_path("taylor_green"),
      {"particles.fill=x < 0.5", "particles.lattice=square", "shifting.coefficient=0"});
  const sph::Particles particles = sph::scene::make_particles(scene);
  EXPECT_EQ(particles.size(), 1250u);
  for (const double x : particles.x)
    EXPECT_LT(x, 0.5);
}

// ---------------------------------------------------------------------------------------------
// Defaults: a file that sets one key is a valid scene, and every other value is the one
// docs/SCENES.md lists (an empty file is refused: tests/scene_hostile_test.cpp).

TEST(Defaults, AreTheDocumentedOnes) {
  const Scene scene =
      sph::scene::load_scene(write_file("empty_scene.toml", "[time]\nt_end = 1.0\n"));
  EXPECT_EQ(scene.name, "empty_scene");
  EXPECT_EQ(scene.description, "");
  EXPECT_EQ(scene.sim.domain.width, 1.0);
  EXPECT_EQ(scene.sim.domain.height, 1.0);
  EXPECT_EQ(scene.sim.fluid.rest_density, 1.0);
  EXPECT_EQ(scene.sim.fluid.eos, sph::EquationOfState::isothermal);
  EXPECT_EQ(scene.sim.fluid.sound_speed, 10.0);
  EXPECT_EQ(scene.sim.fluid.gamma, 1.0);
  EXPECT_EQ(scene.sim.fluid.density, sph::DensityMethod::summation);
  // p(rho0) = c^2 rho0 / gamma of (S-15): a resting lattice is stable with it subtracted.
  EXPECT_EQ(scene.sim.fluid.background_pressure, 100.0);
  EXPECT_EQ(scene.sim.fluid.viscosity.alpha, 0.0);
  EXPECT_EQ(scene.sim.fluid.viscosity.beta, 0.0);
  EXPECT_EQ(scene.sim.fluid.viscosity.eta2, 0.01);
  EXPECT_EQ(scene.lattice.lattice, sph::Lattice::square);
  EXPECT_EQ(scene.lattice.spacing, 0.02);
  EXPECT_EQ(scene.lattice.h_over_dx, 1.3);
  EXPECT_EQ(scene.fill, "1");
  EXPECT_EQ(scene.lattice.jitter, 0.0);
  EXPECT_EQ(scene.lattice.seed, 1u);
  EXPECT_EQ(scene.velocity_u, "0");
  EXPECT_EQ(scene.velocity_v, "0");
  EXPECT_EQ(scene.sim.time.integrator, sph::Integrator::leapfrog);
  EXPECT_EQ(scene.sim.time.cfl, 0.25);
  EXPECT_FALSE(scene.sim.time.adaptive);
  EXPECT_EQ(scene.sim.time.force_factor, 0.25);
  EXPECT_EQ(scene.sim.time.t_end, 1.0);
  EXPECT_EQ(scene.sim.divergence.max_density_deviation, 0.5);
  EXPECT_FALSE(scene.sim.shifting.active());  // particle shifting is off unless a scene sets it
  EXPECT_EQ(scene.sim.shifting.anti_clumping, 0.2);
  EXPECT_EQ(scene.sim.shifting.anti_clumping_exponent, 4.0);
  EXPECT_EQ(scene.sim.shifting.max_shift, 0.1);
  EXPECT_TRUE(scene.sim.shifting.correct_velocity);
  EXPECT_EQ(scene.output.csv_every, 1);
  EXPECT_EQ(scene.output.dump_every, 0);
  EXPECT_EQ(scene.output.fps, 30.0);
  EXPECT_EQ(scene.output.color, "density");
  EXPECT_EQ(scene.output.mode, "field");
  EXPECT_EQ(scene.output.width, 512);
  EXPECT_EQ(scene.output.height, 512);
  EXPECT_FALSE(scene.output.has_color_range);
  EXPECT_EQ(scene.output.colormap, "auto");
  EXPECT_FALSE(scene.output.video);
  EXPECT_EQ(scene.output.video_name, "empty_scene.mp4");
}

// The default background pressure is the fluid's own pressure at rest, p(rho0) (docs/
// NUMERICS.md "Background pressure and the lattice"): c^2 rho0 / gamma for (S-15), which the
// scenes above check only at gamma = 1 and rho0 = 1, and 0 for (S-16). Here an isothermal
// fluid of gamma = 2, rho0 = 1000, c = 3 (4500) and a Tait one: equal to the equation of
// state's pressure to 1e-12 relative (one product and one quotient).
TEST(Defaults, BackgroundPressureIsThePressureAtRest) {
  for (const std::string eos : {"isothermal", "tait"}) {
    const Scene scene = sph::scene::load_scene(write_file(
        "pressure_at_rest_" + eos + ".toml",
        "[fluid]\neos = \"" + eos + "\"\nrest_density = 1000.0\nsound_speed = 3.0\ngamma = 2.0\n"));
    const sph::FluidParams& f = scene.sim.fluid;
    const double at_rest = sph::EquationOfStateModel(f).pressure(f.rest_density);
    EXPECT_NEAR(f.background_pressure, at_rest, 1e-12 * 4500.0) << eos;
    EXPECT_NEAR(f.background_pressure, eos == "tait" ? 0.0 : 4500.0, 1e-9) << eos;
  }
}

TEST(Defaults, IntegersAreAcceptedForFloats) {
  const Scene scene = sph::scene::load_scene(
      write_file("integers.toml", "[domain]\nsize = [2, 1]\n[time]\nt_end = 2\n"));
  EXPECT_EQ(scene.sim.domain.width, 2.0);
  EXPECT_EQ(scene.sim.time.t_end, 2.0);
}

TEST(Defaults, ExpressionsMayBeNumbers) {
  const Scene scene =
      sph::scene::load_scene(write_file("numbers.toml", "[initial]\nu = 0.5\nv = -1\n"));
  EXPECT_EQ(scene.velocity_u, "0.5");
  EXPECT_EQ(scene.velocity_v, "-1");
}

TEST(Defaults, ExpressionsKnowTheBoxAndPi) {
  Scene scene = sph::scene::load_scene(
      write_file("box_constants.toml",
                 "[domain]\nsize = [2.0, 0.5]\n[initial]\nu = \"Lx + 10*Ly\"\nv = \"pi\"\n"));
  const sph::Particles particles = sph::scene::make_particles(scene);
  ASSERT_GT(particles.size(), 0u);
  EXPECT_DOUBLE_EQ(particles.vx[0], 7.0);
  EXPECT_DOUBLE_EQ(particles.vy[0], std::numbers::pi);
}

// ---------------------------------------------------------------------------------------------
// --set overrides

TEST(Overrides, SetNumbersEnumsAndNestedKeys) {
  const Scene scene = sph::scene::load_scene(
      scene_path("taylor_green"),
      {"time.cfl=0.1", "time.integrator=euler", "fluid.viscosity.alpha=0.5", "time.t_end=3",
       "output.color_range=[0.9, 1.1]", "output.video=true", "initial.u=sin(2*pi*y)",
       "particles.lattice=\"hex\"", "name=tg_variant"});
  EXPECT_EQ(scene.sim.time.cfl, 0.1);
  EXPECT_EQ(scene.sim.time.integrator, sph::Integrator::euler);
  EXPECT_EQ(scene.sim.fluid.viscosity.alpha, 0.5);
  EXPECT_EQ(scene.sim.fluid.viscosity.beta, 0.0);  // the file's, untouched
  EXPECT_EQ(scene.sim.time.t_end, 3.0);
  EXPECT_TRUE(scene.output.has_color_range);
  EXPECT_EQ(scene.output.color_min, 0.9);
  EXPECT_EQ(scene.output.color_max, 1.1);
  EXPECT_TRUE(scene.output.video);
  EXPECT_EQ(scene.velocity_u, "sin(2*pi*y)");
  EXPECT_EQ(scene.lattice.lattice, sph::Lattice::hex);
  EXPECT_EQ(scene.name, "tg_variant");
  EXPECT_EQ(scene.output.video_name, "tg_variant.mp4");
}

TEST(Overrides, CreateGroupsTheFileLacks) {
  const Scene scene = sph::scene::load_scene(write_file("no_groups.toml", "description = \"\"\n"),
                                             {"fluid.viscosity.beta=1", "output.width=64"});
  EXPECT_EQ(scene.sim.fluid.viscosity.beta, 1.0);
  EXPECT_EQ(scene.output.width, 64);
}

// --color Q: another quantity than the file's drops the file's range and colour map (chosen
// for the file's quantity) to auto; the file's own quantity keeps them (hydrostatic_repulsive.toml
// colours pressure over [0, rho0 g H] in viridis).
TEST(Overrides, RecolouringKeepsTheRangeOfTheFilesOwnQuantity) {
  const Scene same =
      sph::scene::load_scene(scene_path("hydrostatic_repulsive"), {"output.color=pressure"});
  EXPECT_TRUE(same.output.has_color_range);
  EXPECT_EQ(same.output.color_min, 0.0);
  EXPECT_EQ(same.output.color_max, 1000.0);
  EXPECT_EQ(same.output.colormap, "viridis");
  const Scene other =
      sph::scene::load_scene(scene_path("hydrostatic_repulsive"), {"output.color=density"});
  EXPECT_FALSE(other.output.has_color_range);
  EXPECT_EQ(other.output.colormap, "auto");
  const Scene kept =
      sph::scene::load_scene(scene_path("hydrostatic_repulsive"),
                             {"output.color=density", "output.color_range=[990, 1010]"});
  EXPECT_TRUE(kept.output.has_color_range);
  EXPECT_EQ(kept.output.color_min, 990.0);
}

// output.color_range: "auto" undoes a scene's fixed range (dam_break sets [0, 3]),
// { centre = c } asks for an automatic range symmetric about c; both read back from to_toml.
TEST(Overrides, ColorRangeAutoAndSymmetric) {
  const Scene fixed = sph::scene::load_scene(scene_path("dam_break_repulsive"));
  EXPECT_TRUE(fixed.output.has_color_range);
  const Scene automatic = sph::scene::load_scene(scene_path("dam_break_repulsive"),
                                                 {"output.color_range=auto", "output.units=none"});
  EXPECT_FALSE(automatic.output.has_color_range);
  EXPECT_FALSE(automatic.output.color_range_symmetric);
  const Scene centred = sph::scene::load_scene(
      scene_path("dam_break_repulsive"),
      {"output.color_range={ centre = 1000 }", "output.units=SI", "output.arrows=true"});
  EXPECT_FALSE(centred.output.has_color_range);
  EXPECT_TRUE(centred.output.color_range_symmetric);
  EXPECT_EQ(centred.output.color_centre, 1000.0);
  EXPECT_EQ(centred.output.units, "SI");
  EXPECT_TRUE(centred.output.arrows);
  const Scene back = sph::scene::parse_scene(to_toml(centred), "back.toml");
  expect_same_scene(centred, back);
  for (const char* bad :
       {"output.color_range=fixed", "output.color_range={ middle = 1 }", "output.units=imperial"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(sph::scene::load_scene(scene_path("dam_break_repulsive"), {bad}), SceneError);
  }
  // Defaults write nothing new: a scene without them (units "none" is the default; the
  // scene file says SI) reads back to the same text.
  EXPECT_EQ(to_toml(automatic).find("units"), std::string::npos);
  EXPECT_EQ(to_toml(automatic).find("arrows"), std::string::npos);
}

// output.dye: evaluated at each fluid particle's starting place (walls stay 0), refused
// where it does not compile, named by its key; absent, every dye is 0.
TEST(MakeParticles, DyeIsTheExpressionAtTheStart) {
  Scene scene = sph::scene::load_scene(scene_path("dam_break_repulsive"), {"output.dye=y > 0.1"});
  const sph::Particles p = sph::scene::make_particles(scene);
  ASSERT_EQ(p.dye.size(), p.size());
  int ones = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool fluid = p.kind[i] == sph::ParticleKind::fluid;
    EXPECT_EQ(p.dye[i], fluid && p.y[i] > 0.1 ? 1.0 : 0.0) << i;
    ones += p.dye[i] == 1.0 ? 1 : 0;
  }
  EXPECT_GT(ones, 1000);
  Scene plain = sph::scene::load_scene(scene_path("taylor_green"));
  for (double d : sph::scene::make_particles(plain).dye)
    EXPECT_EQ(d, 0.0);
  const std::string message = load_error(scene_path("taylor_green"), {"output.dye=sin(x"});
  EXPECT_NE(message.find("output.dye"), std::string::npos) << message;
}

TEST(Overrides, LastOneWins) {
  const Scene scene =
      sph::scene::load_scene(scene_path("taylor_green"), {"time.cfl=0.1", "time.cfl=0.2"});
  EXPECT_EQ(scene.sim.time.cfl, 0.2);
}

TEST(Overrides, UnknownKeyFails) {
  const std::string message = load_error(scene_path("taylor_green"), {"fluid.viscosity.gama=1"});
  EXPECT_EQ(message.rfind("--set fluid.viscosity.gama=1: ", 0), 0u) << message;
  EXPECT_NE(message.find("unknown key 'fluid.viscosity.gama'"), std::string::npos) << message;
  EXPECT_NE(message.find("alpha, beta, eta2"), std::string::npos) << message;
  EXPECT_NE(load_error(scene_path("taylor_green"), {"solver.cfl=1"}).find("unknown key"),
            std::string::npos);
  // A group is not a key.
  EXPECT_NE(load_error(scene_path("taylor_green"), {"fluid.viscosity=1"}).find("unknown key"),
            std::string::npos);
}

TEST(Overrides, ValuesGetTheSameChecksAsTheFile) {
  const std::string wrong_type = load_error(scene_path("taylor_green"), {"time.cfl=fast"});
  EXPECT_EQ(wrong_type, "--set time.cfl=fast: expected a number, got a string");
  const std::string out_of_range = load_error(scene_path("taylor_green"), {"time.cfl=-1"});
  EXPECT_EQ(out_of_range, "--set time.cfl=-1: must be > 0, got -1");
  const std::string bad_enum = load_error(scene_path("taylor_green"), {"time.integrator=rk4"});
  EXPECT_NE(bad_enum.find("--set time.integrator=rk4: 'rk4' is not one of"), std::string::npos)
      << bad_enum;
  const std::string bad_expression =
      load_error(scene_path("taylor_green"), {"initial.v=sin(2*pi*x"});
  EXPECT_NE(bad_expression.find("--set initial.v=sin(2*pi*x: cannot parse expression"),
            std::string::npos)
      << bad_expression;
}

// initial.density (docs/SCENES.md): the continuity density's start, read only with
// fluid.initial_density = "expression", and finite and > 0 at every particle (a density
// <= 0 would make the EOS's pressure, and 1/rho in every pair term, meaningless).
TEST(Overrides, InitialDensityExpressionIsChecked) {
  const auto tg = scene_path("taylor_green_plain");
  const std::vector<std::string> continuity = {"fluid.density=continuity",
                                               "fluid.initial_density=expression"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> sets = continuity;
    sets.insert(sets.end(), extra.begin(), extra.end());
    return sets;
  };
  EXPECT_EQ(load_error(tg, with({"initial.density=1 + 0.001 * sin(2 * pi * x)"})), "");
  const std::string missing = load_error(tg, continuity);
  EXPECT_NE(missing.find("fluid.initial_density"), std::string::npos) << missing;
  EXPECT_NE(missing.find("needs initial.density"), std::string::npos) << missing;
  const std::string unused = load_error(tg, {"initial.density=1"});
  EXPECT_NE(unused.find("initial.density"), std::string::npos) << unused;
  EXPECT_NE(unused.find("fluid.initial_density = \"expression\""), std::string::npos) << unused;
  const std::string summation =
      load_error(tg, {"fluid.initial_density=expression", "initial.density=1"});
  EXPECT_NE(summation.find("only the continuity density starts from it"), std::string::npos)
      << summation;
  const std::string negative = load_error(tg, with({"initial.density=x - 0.5"}));
  EXPECT_NE(negative.find("initial.density"), std::string::npos) << negative;
  EXPECT_NE(negative.find("a density must be finite and > 0"), std::string::npos) << negative;
  const std::string infinite = load_error(tg, with({"initial.density=1 / (x - x)"}));
  EXPECT_NE(infinite.find("initial.density"), std::string::npos) << infinite;
  const std::string bad = load_error(tg, with({"initial.density=1 +"}));
  EXPECT_NE(bad.find("initial.density"), std::string::npos) << bad;
}

// Each particle starts with the expression's value at its own (jittered) place.
TEST(TaylorGreen, InitialDensityIsTheExpressionAtEachParticle) {
  Scene scene =
      sph::scene::load_scene(scene_path("taylor_green_plain"),
                             {"fluid.density=continuity", "fluid.initial_density=expression",
                              "particles.jitter=0.1", "initial.density=1 + 0.01 * x * y"});
  const sph::Particles particles = sph::scene::make_particles(scene);
  for (std::size_t i = 0; i < particles.size(); ++i)
    ASSERT_DOUBLE_EQ(particles.density[i], 1.0 + 0.01 * particles.x[i] * particles.y[i]);
  // The Simulation keeps them (InitialDensity::given).
  const sph::Simulation sim(scene.sim, particles);
  const sph::Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    ASSERT_DOUBLE_EQ(p.density[i], 1.0 + 0.01 * p.x[i] * p.y[i]);
}

// Particle shifting (docs/SCENES.md [shifting]): each bad value is refused at its key, and
// the combinations the core does not support are refused at shifting.coefficient.
TEST(Overrides, ShiftingValuesAreChecked) {
  const auto tg = scene_path("taylor_green_plain");
  EXPECT_EQ(load_error(tg, {"shifting.coefficient=-1"}),
            "--set shifting.coefficient=-1: must be >= 0, got -1");
  EXPECT_EQ(load_error(tg, {"shifting.anti_clumping=-0.5"}),
            "--set shifting.anti_clumping=-0.5: must be >= 0, got -0.5");
  EXPECT_EQ(load_error(tg, {"shifting.anti_clumping_exponent=0"}),
            "--set shifting.anti_clumping_exponent=0: must lie in (0, 12], got 0");
  EXPECT_EQ(load_error(tg, {"shifting.max_shift=0.6"}),
            "--set shifting.max_shift=0.6: must lie in (0, 0.5], got 0.6");
  EXPECT_EQ(
      load_error(tg, {"shifting.correct_velocity=1"}),
      "--set shifting.correct_velocity=1: expected a boolean (true or false), got an integer");
  // With continuity density the shift moves the position only (delta+-SPH): accepted.
  EXPECT_EQ(load_error(tg, {"shifting.coefficient=2", "fluid.density=continuity"}), "");
  const std::string walls = load_error(
      tg,
      {"domain.periodic_y=false", "walls.sides=[\"bottom\", \"top\"]", "shifting.coefficient=2"});
  EXPECT_NE(walls.find("shifting.coefficient"), std::string::npos) << walls;
  EXPECT_NE(walls.find("wall-free (periodic) fluid or generalised walls only"), std::string::npos)
      << walls;
  // Generalised walls enter the shift's sums: accepted where the fluid fills a box walled
  // on every closed edge (the cavity, the channel), refused beside a free surface, with
  // walls or without.
  const std::string shift = "shifting.coefficient=3";
  EXPECT_EQ(load_error(scene_path("lid_driven_cavity"), {shift}), "");
  EXPECT_EQ(load_error(scene_path("poiseuille"), {shift}), "");
  const std::string tank = load_error(scene_path("hydrostatic"), {shift});
  EXPECT_NE(tank.find("shifting.coefficient"), std::string::npos) << tank;
  EXPECT_NE(tank.find("needs the fluid to fill the box"), std::string::npos) << tank;
  const std::string open_lid =
      load_error(scene_path("lid_driven_cavity"),
                 {shift, "walls.sides=[\"left\", \"right\", \"bottom\"]", "walls.top_speed=0"});
  EXPECT_NE(open_lid.find("needs every closed edge of the box to be a wall"), std::string::npos)
      << open_lid;
  // Without walls too: a closed axis or a partial fill is a free surface.
  const std::string closed = load_error(tg, {"domain.periodic_y=false", shift});
  EXPECT_NE(closed.find("needs every closed edge of the box to be a wall"), std::string::npos)
      << closed;
  const std::string drop = load_error(tg, {"particles.fill=\"x < 0.5\"", shift});
  EXPECT_NE(drop.find("needs the fluid to fill the box"), std::string::npos) << drop;
  // Off (coefficient 0), the other keys are still checked but nothing else is required.
  EXPECT_EQ(load_error(tg, {"fluid.density=continuity", "shifting.anti_clumping=0"}), "");
  EXPECT_EQ(load_error(tg, {"shifting.coefficient=2"}), "");
}

TEST(Overrides, NeedAnEqualsSign) {
  EXPECT_EQ(load_error(scene_path("taylor_green"), {"time.cfl"}),
            "--set time.cfl: expected group.key=value");
}

TEST(Overrides, RoundTripThroughToToml) {
  const Scene scene = sph::scene::load_scene(
      scene_path("random_flow"),
      {"particles.lattice=hex", "output.color_range=[0.25, 1e-3]", "fluid.eos=tait",
       "fluid.gamma=7", "fluid.density=continuity", "time.adaptive=true",
       "description=\"quotes \\\" and back\\\\slashes\"", "output.color_range=[-0.5, 1e-3]"});
  EXPECT_EQ(scene.description, "quotes \" and back\\slashes");
  const Scene again =
      sph::scene::load_scene(write_file("overridden.toml", sph::scene::to_toml(scene)));
  expect_same_scene(scene, again);
  const Scene shifted = sph::scene::load_scene(
      scene_path("taylor_green"),
      {"shifting.coefficient=2.5", "shifting.anti_clumping=0.1", "shifting.max_shift=0.05",
       "shifting.correct_velocity=false", "shifting.anti_clumping_exponent=3"});
  expect_same_scene(
      shifted, sph::scene::load_scene(write_file("shifted.toml", sph::scene::to_toml(shifted))));
}

// ---------------------------------------------------------------------------------------------
// Errors: one line, with file, line and key.

TEST(Errors, MissingFile) {
  const auto path = temp_dir() / "no_such_scene.toml";
  EXPECT_EQ(load_error(path), path.string() + ": cannot open scene file");
  EXPECT_EQ(load_error(temp_dir()), temp_dir().string() + ": cannot open scene file");
}

TEST(Errors, TomlSyntaxErrorGivesItsLine) {
  const auto path = write_file("syntax.toml", "name = \"x\"\n[fluid]\nsound_speed = = 3\n");
  const std::string message = load_error(path);
  EXPECT_EQ(message.rfind(path.string() + ":3:", 0), 0u) << message;
  EXPECT_NE(message.find("TOML syntax error"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(Errors, DerivedCheckOnADefaultPointsAtTheFile) {
  // domain.size is absent (1 x 1), but spacing 0.2 makes 6h = 1.56 > 1.
  const auto path = write_file("derived.toml", "[particles]\nspacing = 0.2\n");
  const std::string message = load_error(path);
  EXPECT_EQ(message.rfind(path.string() + ": key 'domain.size': box 1 x 1 is smaller than 6h", 0),
            0u)
      << message;
}

TEST(Errors, SceneErrorKeepsItsParts) {
  try {
    sph::scene::load_scene(write_file("parts.toml", "[time]\n\ncfl = -2\n"));
    FAIL() << "no error";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.key(), "time.cfl");
    EXPECT_EQ(error.where(), (temp_dir() / "parts.toml").string() + ":3:7");
    EXPECT_EQ(std::string(error.what()), error.where() + ": key 'time.cfl': must be > 0, got -2");
  }
}

struct ErrorCase {
  std::string label;     ///< also the file's stem
  std::string content;   ///< the scene file
  int line;              ///< the line the message must name
  std::string key;       ///< the key the message must name
  std::string fragment;  ///< a part of the explanation
};

void PrintTo(const ErrorCase& error_case, std::ostream* out) {
  *out << error_case.label;
}

class SceneErrors : public testing::TestWithParam<ErrorCase> {};

TEST_P(SceneErrors, NameFileLineAndKey) {
  const ErrorCase& error_case = GetParam();
  const auto path = write_file(error_case.label + ".toml", error_case.content);
  const std::string message = load_error(path);
  ASSERT_FALSE(message.empty()) << "loaded without error";
  const std::string position = error_case.label + ".toml:" + std::to_string(error_case.line) + ":";
  EXPECT_NE(message.find(position), std::string::npos) << message;
  EXPECT_NE(message.find("key '" + error_case.key + "'"), std::string::npos) << message;
  EXPECT_NE(message.find(error_case.fragment), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

const std::vector<ErrorCase> error_cases{
    // Unknown names
    {"unknown_group", "name = \"x\"\n[domian]\nsize = [1.0, 1.0]\n", 2, "domian",
     "unknown group [domian]"},
    {"unknown_key", "[time]\ncfl = 0.2\ntend = 2\n", 3, "time.tend", "unknown key; [time] holds"},
    {"unknown_top_level_key", "spacing = 0.02\n", 1, "spacing", "unknown key"},
    {"unknown_nested_key", "[fluid.viscosity]\nalfa = 1\n", 2, "fluid.viscosity.alfa",
     "unknown key"},
    {"first_unknown_in_file_order", "[time]\nzzz = 1\n[aaa]\n", 2, "time.zzz", "unknown key"},
    {"group_not_a_table", "fluid = 3\n", 1, "fluid", "expected a table"},
    // Wrong types
    {"number_is_string", "[fluid]\nsound_speed = \"fast\"\n", 2, "fluid.sound_speed",
     "expected a number, got a string"},
    {"boolean_is_integer", "[time]\nadaptive = 1\n", 2, "time.adaptive", "expected a boolean"},
    {"integer_is_float", "[output]\nwidth = 512.5\n", 2, "output.width", "expected an integer"},
    {"string_is_integer", "[fluid]\neos = 1\n", 2, "fluid.eos", "expected a string"},
    {"pair_is_number", "[domain]\nsize = 1.0\n", 2, "domain.size", "expected an array"},
    {"pair_too_short", "[domain]\nsize = [1.0]\n", 2, "domain.size", "1 elements"},
    {"pair_element_string", "[domain]\nsize = [1.0,\n  \"a\"]\n", 3, "domain.size",
     "expected a number"},
    {"expression_is_boolean", "[initial]\nu = true\n", 2, "initial.u", "expected an expression"},
    {"not_finite", "[time]\nt_end = inf\n", 2, "time.t_end", "finite"},
    // Expressions
    {"expression_syntax", "[initial]\nu = \"sin(2*pi*x\"\n", 2, "initial.u",
     "cannot parse expression \"sin(2*pi*x\""},
    {"expression_unknown_variable", "[initial]\nv = \"z + 1\"\n", 2, "initial.v",
     "Unexpected token \"z\""},
    {"expression_fill", "[particles]\nfill = \"x <\"\n", 2, "particles.fill", "cannot parse"},
    {"expression_list", "[initial]\nu = \"1, 2\"\n", 2, "initial.u", "one expression"},
    {"fill_selects_nothing", "[particles]\nfill = \"x > 2\"\n", 2, "particles.fill",
     "selects no lattice site"},
    {"velocity_not_finite", "[initial]\nu = \"1/(x - x)\"\n", 2, "initial.u", "evaluates to inf"},
    // Ranges: [domain]
    {"domain_width_zero", "[domain]\nsize = [0.0, 1.0]\n", 2, "domain.size", "width must be > 0"},
    {"domain_height_negative", "[domain]\nsize = [1.0, -1.0]\n", 2, "domain.size",
     "height must be > 0"},
    {"box_narrower_than_6h", "[domain]\nsize = [0.1, 1.0]\n", 2, "domain.size", "smaller than 6h"},
    {"box_lower_than_6h", "[domain]\nsize = [1.0, 0.15]\n", 2, "domain.size", "smaller than 6h"},
    // [fluid]
    {"rest_density_zero", "[fluid]\nrest_density = 0\n", 2, "fluid.rest_density", "> 0"},
    {"sound_speed_negative", "[fluid]\nsound_speed = -10\n", 2, "fluid.sound_speed", "> 0"},
    {"gamma_zero", "[fluid]\ngamma = 0.0\n", 2, "fluid.gamma", "must be > 0"},
    {"tait_gamma_one", "[fluid]\neos = \"tait\"\ngamma = 1.0\n", 3, "fluid.gamma",
     "must be > 1 with the Tait equation of state"},
    {"eos_unknown", "[fluid]\neos = \"ideal\"\n", 2, "fluid.eos",
     "'ideal' is not one of isothermal | tait"},
    {"density_unknown", "[fluid]\ndensity = \"sph\"\n", 2, "fluid.density",
     "not one of summation | continuity"},
    {"alpha_negative", "[fluid.viscosity]\nalpha = -0.5\n", 2, "fluid.viscosity.alpha", ">= 0"},
    {"beta_negative", "[fluid.viscosity]\nbeta = -1\n", 2, "fluid.viscosity.beta", ">= 0"},
    {"eta2_zero", "[fluid.viscosity]\neta2 = 0\n", 2, "fluid.viscosity.eta2", "> 0"},
    {"nu_negative", "[fluid.viscosity]\nnu = -0.01\n", 2, "fluid.viscosity.nu", "must be >= 0"},
    {"nu_not_a_number", "[fluid.viscosity]\nnu = \"0.01\"\n", 2, "fluid.viscosity.nu",
     "expected a number"},
    {"nu_eta2_zero", "[fluid.viscosity]\nnu_eta2 = 0\n", 2, "fluid.viscosity.nu_eta2", "> 0"},
    // A time step so small that the run would not end: more than 1e12 steps to t_end.
    {"nu_run_without_end", "[fluid.viscosity]\nnu = 1e20\n", 2, "fluid.viscosity.nu",
     "steps to time.t_end"},
    {"sound_speed_run_without_end", "[fluid]\nsound_speed = 1e30\n", 2, "fluid.sound_speed",
     "a run that would not end"},
    // [particles]
    {"lattice_unknown", "[particles]\nlattice = \"triangle\"\n", 2, "particles.lattice",
     "not one of square | hex"},
    {"spacing_zero", "[particles]\nspacing = 0\n", 2, "particles.spacing", "must be > 0"},
    {"spacing_negative", "[particles]\nspacing = -0.02\n", 2, "particles.spacing", "> 0"},
    {"spacing_too_coarse", "[domain]\nsize = [1.0, 1.0]\n[particles]\nspacing = 0.8\n", 4,
     "particles.spacing", "fewer than 2 lattice sites"},
    {"h_over_dx_zero", "[particles]\nh_over_dx = 0\n", 2, "particles.h_over_dx", "[0.5, 3]"},
    {"h_over_dx_above_3", "[particles]\nh_over_dx = 3.5\n", 2, "particles.h_over_dx", "[0.5, 3]"},
    {"jitter_negative", "[particles]\njitter = -0.1\n", 2, "particles.jitter", "[0, 0.5)"},
    {"jitter_half", "[particles]\njitter = 0.5\n", 2, "particles.jitter", "[0, 0.5)"},
    {"seed_negative", "[particles]\nseed = -1\n", 2, "particles.seed", ">= 0"},
    // [time]
    {"integrator_unknown", "[time]\nintegrator = \"rk4\"\n", 2, "time.integrator",
     "not one of euler | modified_euler | predictor_corrector | leapfrog"},
    {"cfl_zero", "[time]\ncfl = 0.0\n", 2, "time.cfl", "must be > 0"},
    {"t_end_zero", "[time]\nt_end = 0\n", 2, "time.t_end", "must be > 0"},
    {"t_end_negative", "[time]\nt_end = -1.0\n", 2, "time.t_end", "must be > 0"},
    {"force_factor_zero", "[time]\nforce_factor = 0\n", 2, "time.force_factor", "> 0"},
    {"max_density_deviation_zero", "[time]\nmax_density_deviation = 0\n", 2,
     "time.max_density_deviation", "> 0"},
    // [output]
    {"csv_every_zero", "[output]\ncsv_every = 0\n", 2, "output.csv_every", ">= 1"},
    {"dump_every_negative", "[output]\ndump_every = -1\n", 2, "output.dump_every", ">= 0"},
    {"fps_zero", "[output]\nfps = 0\n", 2, "output.fps", "(0, 10000]"},
    {"color_unknown", "[output]\ncolor = \"enstrophy\"\n", 2, "output.color",
     "not one of density | speed | pressure"},
    {"mode_unknown", "[output]\nmode = \"points\"\n", 2, "output.mode",
     "not one of field | particles"},
    {"width_too_small", "[output]\nwidth = 8\n", 2, "output.width", "[64, 8192]"},
    {"width_too_large", "[output]\nwidth = 10000\n", 2, "output.width", "[64, 8192]"},
    {"width_odd", "[output]\nwidth = 513\n", 2, "output.width", "even"},
    {"height_too_small", "[output]\nheight = 15\n", 2, "output.height", "[64, 8192]"},
    {"height_too_large", "[output]\nheight = 8194\n", 2, "output.height", "[64, 8192]"},
    {"width_beyond_int", "[output]\nwidth = 10000000000\n", 2, "output.width", "out of range"},
    {"color_range_equal", "[output]\ncolor_range = [1.0, 1.0]\n", 2, "output.color_range",
     "min < max"},
    {"color_range_reversed", "[output]\ncolor_range = [2, 1]\n", 2, "output.color_range",
     "min < max"},
    {"colormap_empty", "[output]\ncolormap = \"\"\n", 2, "output.colormap", "must not be empty"},
    {"video_name_empty", "[output]\nvideo_name = \"\"\n", 2, "output.video_name",
     "must not be empty"},
    {"name_empty", "name = \"\"\n", 1, "name", "must not be empty"},
    {"name_with_slash", "name = \"a/b\"\n", 1, "name", "path separator"},
};

INSTANTIATE_TEST_SUITE_P(Table, SceneErrors, testing::ValuesIn(error_cases),
                         [](const auto& param_info) { return param_info.param.label; });

}  // namespace

// sph-render end to end: shipped scenes run, bad input fails cleanly with exit 2 and a
// message naming file, line and key, divergence exits 3 keeping the CSV, outputs are
// never overwritten without --force.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "cli_helpers.hpp"
#include "scene/scene.hpp"
#include "shipped_scenes.hpp"
#include "sph/pair_sweeps.hpp"

namespace {

namespace fs = std::filesystem;

using Result = sph::testing::CliResult;
using sph::testing::count_lines;
using sph::testing::read_file;

Result run(const std::string& args) {
  return sph::testing::run_cli(args);
}
std::string scene(const std::string& name) {
  return sph::testing::scene_path(name);
}
fs::path fresh_dir(const std::string& name) {
  return sph::testing::fresh_dir("cli_test", name);
}
std::string read(const fs::path& path) {
  return read_file(path);
}

fs::path write_scene(const std::string& name, const std::string& text) {
  const fs::path path = fs::path(SPH_BINARY_DIR) / "cli_test_out" / (name + ".toml");
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

// Every shipped scene runs 3 steps from the command line: exit 0, a header plus 4 rows
// (steps 0..3) in diagnostics.csv, run.json says completed, the first and final dumps exist.
// The CSV's leading columns are fixed; the wall and gravity potentials follow them.
TEST(Cli, EveryShippedSceneRunsAFewSteps) {
  const std::vector<std::string> names = sph_test::shipped_scene_names();
  ASSERT_FALSE(names.empty()) << sph_test::scenes_folder();
  for (const std::string& name : names) {
    const fs::path out = fresh_dir(name);
    const Result r = run(scene(name) + " --out " + out.string() +
                         " --steps 3 --no-render --quiet --set output.csv_every=1");
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.output;
    const std::string csv = read(out / "diagnostics.csv");
    EXPECT_EQ(count_lines(csv), 5) << name;
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "step,time,dt,kinetic_energy,internal_energy,dissipated_energy,total_energy,"
              "momentum_x,momentum_y,density_min,density_max,density_mean,max_speed,"
              "dt_force_violations,wall_energy,gravity_energy");
    const std::string summary = read(out / "run.json");
    // Walls and gravity exchange momentum with the fluid, and so does particle shifting's
    // velocity correction: the summary says so.
    const sph::scene::Scene loaded = sph::scene::load_scene(scene(name));
    const bool walls = loaded.walls.left || loaded.walls.right || loaded.walls.bottom ||
                       loaded.walls.top || !loaded.walls.segments.empty() ||
                       !loaded.wall_region.empty();
    const bool conserving =
        !walls && !loaded.sim.fluid.has_gravity() && !loaded.sim.shifting.active();
    EXPECT_NE(
        summary.find(conserving ? "\"momentum_conserved\": true" : "\"momentum_conserved\": false"),
        std::string::npos)
        << name;
    EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << name;
    EXPECT_NE(summary.find("\"steps\": 3,"), std::string::npos) << name;
    EXPECT_TRUE(fs::exists(out / "particles" / "particles_000000.csv")) << name;
    EXPECT_TRUE(fs::exists(out / "particles" / "particles_000003.csv")) << name;
    EXPECT_TRUE(fs::exists(out / "diagnostics.png")) << name << ": " << r.output;
  }
}

// --dump-every K writes every K steps plus the first and the final state; the dump has one
// row per particle with the documented columns.
TEST(Cli, ParticleDumps) {
  const fs::path out = fresh_dir("dumps");
  const Result r = run(scene("taylor_green") + " --out " + out.string() +
                       " --steps 5 --dump-every 2 --no-render --no-plot --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"particles_000000.csv", "particles_000002.csv", "particles_000004.csv",
                           "particles_000005.csv"}) {
    EXPECT_TRUE(fs::exists(out / "particles" / name)) << name;
  }
  EXPECT_FALSE(fs::exists(out / "particles" / "particles_000001.csv"));
  const std::string dump = read(out / "particles" / "particles_000005.csv");
  EXPECT_EQ(dump.substr(0, dump.find('\n')), "x,y,vx,vy,density,pressure");
  EXPECT_EQ(count_lines(dump), 2901);  // header + 50 x 58 hex lattice
}

// The top-level number `key` of run.json, -1 if it has none.
double json_number(const std::string& summary, const std::string& key) {
  const auto json = nlohmann::json::parse(summary);
  return json.contains(key) ? json[key].get<double>() : -1.0;
}

// run.json reports the speed and the memory of the run: ns per particle-step is the inverse
// of particle-steps per second (to 1e-9), and the peak resident memory holds at least the
// particles' own arrays (10 doubles, an id and a kind: 85 bytes each) and at most a loose
// bound of 256 MiB + 384 B each (the memory estimate itself: resources_test and
// bench/memory-estimate.py).
TEST(Cli, RunSummaryReportsSpeedAndPeakMemory) {
  const fs::path out = fresh_dir("speed_memory");
  const Result r = run(scene("taylor_green") + " --out " + out.string() +
                       " --steps 3 --no-render --no-plot --quiet --set particles.spacing=0.004");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = read(out / "run.json");
  const double particles = json_number(summary, "particles");
  const double rate = json_number(summary, "particle_steps_per_second");
  const double ns = json_number(summary, "ns_per_particle_step");
  const double peak = json_number(summary, "peak_resident_bytes");
  const double per_particle = json_number(summary, "peak_resident_bytes_per_particle");
  ASSERT_GT(particles, 70000.0);  // 250 x 289 hex lattice
  ASSERT_GT(rate, 0.0);
  EXPECT_NEAR(ns * rate, 1e9, 1.0);
  EXPECT_GE(peak, 85.0 * particles);
  EXPECT_LE(peak, 256.0 * (1 << 20) + 384.0 * particles);
  EXPECT_NEAR(per_particle * particles, peak, 1e-6 * peak);
  // The sweeps' instruction set: the widest this build and CPU run (the test runs on the
  // same CPU as the run it started).
  const std::string isa =
      std::string("\"pair_sweeps\": \"") + sph::sweeps::name(sph::sweeps::best_isa()) + "\"";
  EXPECT_NE(summary.find(isa), std::string::npos) << isa << " in " << summary;
}

// run.json's threads is the count the run used: --threads 2 gives 2 threads to 11,600
// particles and 1 to 460 (at most one thread per 1024 particles, SimulationParams).
TEST(Cli, RunSummaryReportsTheThreadsUsed) {
  for (const auto& [spacing, expected] : {std::pair{"0.01", 2.0}, std::pair{"0.05", 1.0}}) {
    const fs::path out = fresh_dir(std::string("threads_") + spacing);
    const Result r = run(scene("taylor_green") + " --out " + out.string() +
                         " --steps 2 --threads 2 --no-render --no-plot --quiet" +
                         " --set particles.spacing=" + spacing);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(json_number(read(out / "run.json"), "threads"), expected) << spacing;
  }
}

// --set overrides reach the run: the resolved scene in run.json carries them.
TEST(Cli, SetOverridesAreApplied) {
  const fs::path out = fresh_dir("overrides");
  const Result r = run(scene("taylor_green") + " --out " + out.string() +
                       " --steps 2 --set time.integrator=euler --set fluid.viscosity.alpha=0.5"
                       " --no-render --no-plot --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = read(out / "run.json");
  EXPECT_NE(summary.find("integrator = \\\"euler\\\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("alpha = 0.5"), std::string::npos);
  EXPECT_NE(summary.find("\"artificial_viscosity\": true"), std::string::npos);
}

// --color-range LO,HI fixes the range, auto undoes a scene's (both are output.color_range).
TEST(Cli, ColorRangeOption) {
  const fs::path out = fresh_dir("color_range");
  Result r = run(scene("dam_break_repulsive") + " --out " + out.string() +
                 " --steps 1 --color-range 0.5,2.5 --no-render --no-plot --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read(out / "run.json").find("color_range = [0.5, 2.5]"), std::string::npos);
  r = run(scene("dam_break_repulsive") + " --out " + out.string() +
          " --force --steps 1 --color-range auto --no-render --no-plot --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read(out / "run.json").find("color_range"), std::string::npos);
}

struct BadInput {
  const char* name;
  std::string args;
  std::string expected;  // a piece of the one-line message
};

// Each kind of bad input: exit 2, a message naming the file (and line and key where there
// is one), and no output folder created.
TEST(Cli, BadInputExitsTwoWithAMessage) {
  const fs::path syntax = write_scene("syntax", "[domain]\nsize = [1.0, 1.0\n");
  const fs::path unknown = write_scene("unknown", "[fluid]\nrest_density = 1.0\nviscosty = 2\n");
  const fs::path type = write_scene("type", "[time]\ncfl = \"fast\"\n");
  const fs::path expression = write_scene("expression", "[initial]\nu = \"sin(2*pi*x\"\n");
  const fs::path range = write_scene("range", "[particles]\nspacing = -0.1\n");
  for (const BadInput& c : {
           BadInput{"missing file", "/nonexistent/scene.toml", "/nonexistent/scene.toml"},
           BadInput{"syntax", syntax.string(), "syntax.toml:2"},
           BadInput{"unknown key", unknown.string(), "unknown.toml:3"},
           BadInput{"unknown key name", unknown.string(), "viscosty"},
           BadInput{"wrong type", type.string(), "type.toml:2"},
           BadInput{"wrong type key", type.string(), "time.cfl"},
           BadInput{"expression", expression.string(), "initial.u"},
           BadInput{"out of range", range.string(), "particles.spacing"},
           BadInput{"cfl <= 0", scene("taylor_green") + " --set time.cfl=0", "time.cfl"},
           BadInput{"box too small", scene("taylor_green") + " --set domain.size=[0.1,0.1]",
                    "domain.size"},
           BadInput{"unknown --set", scene("taylor_green") + " --set fluid.nope=1", "fluid.nope"},
           BadInput{"unknown option", scene("taylor_green") + " --frobnicate", "--frobnicate"},
           BadInput{"bad --steps", scene("taylor_green") + " --steps many", "--steps"},
           BadInput{"misspelt option", scene("taylor_green") + " --treads 2",
                    "did you mean --threads?"},
           BadInput{"--threads 0", scene("taylor_green") + " --threads 0", "--threads"},
           BadInput{"--color-range one number", scene("taylor_green") + " --color-range 1",
                    "--color-range"},
           BadInput{"--color-range reversed", scene("taylor_green") + " --color-range 2,1",
                    "output.color_range"},
           BadInput{"--threads -1", scene("taylor_green") + " --threads -1", "--threads"},
           BadInput{"--threads 1025", scene("taylor_green") + " --threads 1025", "--threads"},
           BadInput{"--threads 2^32+1", scene("taylor_green") + " --threads 4294967297",
                    "4294967297"},
       }) {
    std::string dir_name = std::string("bad_") + c.name;
    for (char& ch : dir_name) {
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    const fs::path out = fresh_dir(dir_name);
    const Result r = run(c.args + " --out " + out.string() + " --no-render --quiet");
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << c.name << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
}

// --threads beyond the machine's cores runs on at most the cores (the results are
// bit-identical for any count): run.json's threads is between 1 and the core count.
TEST(Cli, ThreadsAreCappedToTheCores) {
  const fs::path out = fresh_dir("threads_capped");
  const Result r = run(scene("taylor_green") + " --out " + out.string() +
                       " --steps 1 --threads 1024 --no-render --no-plot --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double threads = json_number(read(out / "run.json"), "threads");
  EXPECT_GE(threads, 1.0);
  EXPECT_LE(threads, static_cast<double>(std::max(1u, std::thread::hardware_concurrency())));
}

// An existing, non-empty output folder is refused (exit 4) and left as it was; --force
// replaces the run's files but not a user's own file in it.
TEST(Cli, ExistingOutputIsNotOverwrittenWithoutForce) {
  const fs::path out = fresh_dir("existing");
  fs::create_directories(out);
  std::ofstream(out / "diagnostics.csv") << "precious\n";
  std::ofstream(out / "notes.txt") << "mine\n";
  const std::string args =
      scene("taylor_green") + " --out " + out.string() + " --steps 1 --no-render --no-plot --quiet";
  const Result refused = run(args);
  EXPECT_EQ(refused.exit_code, 4) << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos);
  EXPECT_EQ(read(out / "diagnostics.csv"), "precious\n");
  const Result forced = run(args + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(read(out / "diagnostics.csv"), "precious\n");
  EXPECT_EQ(read(out / "notes.txt"), "mine\n");
}

// A run that diverges (explicit Euler far beyond its stable step) stops with exit 3, says
// at which step and why, run.json says diverged, and the CSV holds a row for every step up
// to the last good one (csv_every = 1): the header, step 0, and steps 1 .. N-1.
TEST(Cli, DivergedRunExitsThreeAndKeepsTheCsv) {
  const fs::path out = fresh_dir("diverged");
  const Result r = run(scene("taylor_green") + " --out " + out.string() +
                       " --set time.integrator=euler --set time.cfl=2.5 --no-render --no-plot");
  ASSERT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("diverged at step"), std::string::npos) << r.output;
  const std::string summary = read(out / "run.json");
  EXPECT_NE(summary.find("\"status\": \"diverged\""), std::string::npos);
  const auto steps = static_cast<int>(json_number(summary, "steps"));
  EXPECT_GT(steps, 0);
  EXPECT_EQ(count_lines(read(out / "diagnostics.csv")), 1 + steps);  // header + 0..steps-1
}

TEST(Cli, HelpDocumentsEveryOption) {
  const Result r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option :
       {"--out", "--force", "--set", "--steps", "--t-end", "--threads", "--dump-every",
        "--no-render", "--color", "--mode", "--video", "--quiet", "--help"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
}

// run.json's total_mass is the fluid's mass, the M that scripts/plot-diagnostics divides the
// momentum drift by: a periodic box filled at rest density rho0 = 1 holds M = rho0 x area
// = 1 (to the lattice's summation-density normalisation, well within 1 %).
TEST(Cli, RunSummaryHasTheTotalMass) {
  const fs::path out = fresh_dir("total_mass");
  const Result r = run(scene("taylor_green") + " --out " + out.string() +
                       " --steps 1 --no-render --no-plot --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string summary = read(out / "run.json");
  EXPECT_NEAR(json_number(summary, "total_mass"), 1.0, 0.01) << summary;
}

}  // namespace

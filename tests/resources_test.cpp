// Hostile resources: an output folder that cannot be created, a disk that fills (imitated
// with a file-size limit, RLIMIT_FSIZE, under which write() fails with EFBIG), and a scene
// asking for more memory than the machine holds. Each ends with a clear message and its
// exit code (4 for output, 2 for the scene), and what was written before stays whole. And
// the memory estimate those refusals rest on (app/resources.hpp), part by part.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/resources.hpp"
#include "cli_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::CliProcess;
using sph::testing::count_lines;
using sph::testing::read_file;
using sph::testing::run_cli;

const std::string kSmall = " --set particles.spacing=0.04 --no-render --no-plot --quiet";

TEST(Resources, OutputFolderThatCannotBeCreatedExitsFour) {
  const fs::path dir = sph::testing::fresh_dir("resources", "parent_is_a_file");
  fs::create_directories(dir);
  std::ofstream(dir / "file") << "not a folder\n";
  for (const fs::path& out : {dir / "file" / "run", fs::path("/proc/self/sph2d-run")}) {
    const auto r =
        run_cli(sph::testing::scene_path("taylor_green") + " --out " + out.string() + kSmall);
    EXPECT_EQ(r.exit_code, 4) << out << ": " << r.output;
    EXPECT_NE(r.output.find(out.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("cannot create output folder"), std::string::npos) << r.output;
  }
  EXPECT_EQ(read_file(dir / "file"), "not a folder\n");
}

/// No temporary or partial file was left behind in `dir` or its folders.
void expect_no_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << entry.path();
  }
}

// The disk fills while the CSV grows: exit 4 naming the file and the reason, the CSV holds
// only complete rows, and the files written before (run.json, the first dump) are whole.
TEST(Resources, DiskFullWhileWritingTheCsvExitsFourKeepingCompleteRows) {
  const fs::path out = sph::testing::fresh_dir("resources", "csv_full");
  const rlim_t limit = 100'000;  // bytes per file: the first dump (~80 kB) fits, the CSV not
  std::vector<std::string> args{sph::testing::scene_path("taylor_green"),
                                "--out",
                                out.string(),
                                "--steps",
                                "2000",
                                "--set",
                                "particles.spacing=0.04",
                                "--no-render",
                                "--no-plot",
                                "--quiet"};
  CliProcess process(args, out.string() + ".log", limit);
  EXPECT_EQ(process.wait(), 4);
  const std::string log = read_file(out.string() + ".log");
  EXPECT_NE(log.find("diagnostics.csv"), std::string::npos) << log;
  EXPECT_NE(log.find("File too large"), std::string::npos) << log;

  const std::string csv = read_file(out / "diagnostics.csv");
  EXPECT_LE(csv.size(), limit);
  EXPECT_GT(count_lines(csv), 100);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  // Every row complete: as many fields as the header.
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  const auto fields = std::count(line.begin(), line.end(), ',');
  EXPECT_GE(fields, 13);
  while (std::getline(lines, line))
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), fields) << line;
  const std::string summary = read_file(out / "run.json");
  EXPECT_EQ(summary.substr(summary.size() - 2), "}\n");
  const long particles = nlohmann::json::parse(summary).at("particles").get<long>();
  EXPECT_EQ(count_lines(read_file(out / "particles" / "particles_000000.csv")), particles + 1);
  expect_no_temporaries(out);
}

// The disk fills while a dump is written: the dump is written under a temporary name, which
// is removed, so no partial dump appears; run.json and the CSV's rows stay whole.
TEST(Resources, DiskFullWhileWritingADumpLeavesNoPartialFile) {
  const fs::path out = sph::testing::fresh_dir("resources", "dump_full");
  std::vector<std::string> args{sph::testing::scene_path("taylor_green"),
                                "--out",
                                out.string(),
                                "--steps",
                                "5",
                                "--set",
                                "particles.spacing=0.04",
                                "--no-render",
                                "--no-plot",
                                "--quiet"};
  CliProcess process(args, out.string() + ".log", 20'000);
  EXPECT_EQ(process.wait(), 4);
  const std::string log = read_file(out.string() + ".log");
  EXPECT_NE(log.find("particles_000000.csv"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "particles" / "particles_000000.csv"));
  EXPECT_EQ(count_lines(read_file(out / "diagnostics.csv")), 2);  // header and step 0
  const std::string summary = read_file(out / "run.json");
  EXPECT_EQ(summary.substr(summary.size() - 2), "}\n");
  expect_no_temporaries(out);
}

// About 10^9 lattice sites: refused before anything is allocated or written, in moments,
// with the estimate and what the machine has.
TEST(Resources, SceneLargerThanTheMemoryIsRefusedWithTheEstimate) {
  const fs::path out = sph::testing::fresh_dir("resources", "too_large");
  const auto start = std::chrono::steady_clock::now();
  const auto r = run_cli(sph::testing::scene_path("taylor_green") + " --out " + out.string() +
                         " --set particles.spacing=3e-5 --no-render --quiet");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("particles, which need about"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GiB"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("available"), std::string::npos) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_LT(seconds, 20.0);
  EXPECT_FALSE(fs::exists(out));

  // More sites than the core can number: refused by the scene itself.
  const auto huge = run_cli(sph::testing::scene_path("taylor_green") + " --out " + out.string() +
                            " --set particles.spacing=1e-5 --no-render --quiet");
  EXPECT_EQ(huge.exit_code, 2) << huge.output;
  EXPECT_NE(huge.output.find("particles.spacing"), std::string::npos) << huge.output;
  EXPECT_NE(huge.output.find("4294967294"), std::string::npos) << huge.output;
  EXPECT_FALSE(fs::exists(out));
}

// The memory check's two stages: laying 2 M particles fits under a 950 MB address-space
// limit, their run with a VTK file (about 1 GB) does not: refused once they are laid,
// with the estimate's parts, exit 2, and nothing written. (ASan's shadow memory cannot
// live under such a limit.)
TEST(Resources, RunLargerThanTheMemoryIsRefusedOnceItsParticlesAreLaid) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "an address-space limit and AddressSanitizer do not mix";
#endif
  const fs::path out = sph::testing::fresh_dir("resources", "run_too_large");
  const auto r = sph::testing::run_shell(
      "ulimit -v 950000 && " + std::string(SPH_RENDER_EXE) + " " +
      sph::testing::scene_path("taylor_green") + " --out " + out.string() +
      " --set particles.spacing=0.00076 --no-render --vtk-every 1 --steps 1 --no-plot --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("particles (and 0 wall particles) need about"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("VTK or checkpoint encoding"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" available ("), std::string::npos) << r.output;
  EXPECT_EQ(count_lines(r.output), 1) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// ---------------------------------------------------------------------------------------
// The estimate's parts, each counted in resources.cpp from the arrays the code allocates.

using sph::app::estimate_memory;
using sph::app::MemoryEstimate;
using sph::app::MemoryInputs;

MemoryInputs fluid_only(std::int64_t particles, std::int64_t cells) {
  MemoryInputs in;
  in.fluid_particles = particles;
  in.grid_cells = cells;
  return in;  // leapfrog, summation density, inviscid: 2 values kept of a step's start
}

// A leapfrog fluid particle: sph::Particles 85, the sort's scratch 13, the grid's index and
// cell 8, p / rho^2 8, v(n+1/2) 16 = 130 bytes; a cell 8; laying the lattice 125 a site.
TEST(MemoryEstimate, CountsEachFluidParticleAndCell) {
  const MemoryEstimate a = estimate_memory(fluid_only(1000, 300));
  const MemoryEstimate b = estimate_memory(fluid_only(3000, 700));
  EXPECT_EQ(b.particles - a.particles, 2000 * 130);
  EXPECT_EQ(b.grid - a.grid, 400 * 8);
  EXPECT_EQ(b.setup - a.setup, 2000 * 125);
  EXPECT_EQ(a.frames, 0);
  EXPECT_EQ(a.output, 0);
  EXPECT_EQ(a.base, b.base);
  EXPECT_GT(a.base, std::int64_t{40} << 20);  // the libraries: tens of MB before any particle
  EXPECT_EQ(a.peak(), a.base + std::max(a.setup, a.particles + a.grid));
  EXPECT_EQ(sph::app::estimate_peak_bytes(fluid_only(1000, 300)), a.peak());
}

// What the physics adds per particle: 8 for each value kept of a step's start, 8 for the
// heating (viscosity or density diffusion, once for both), 16 for the diffusion's pair arrays
// and 104 more for Antuono's gradients, 32 for particle shifting.
TEST(MemoryEstimate, PhysicsThatKeepsMoreArraysCostsMore) {
  MemoryInputs in = fluid_only(1000, 0);
  const std::int64_t leapfrog = estimate_memory(in).particles;
  in.step_copies = 8;  // predictor-corrector with continuity density
  EXPECT_EQ(estimate_memory(in).particles - leapfrog, 1000 * 6 * 8);
  in.step_copies = 2;
  in.viscosity = true;
  EXPECT_EQ(estimate_memory(in).particles - leapfrog, 1000 * 8);
  in.diffusion = true;
  EXPECT_EQ(estimate_memory(in).particles - leapfrog, 1000 * (8 + 16));
  in.viscosity = false;
  EXPECT_EQ(estimate_memory(in).particles - leapfrog, 1000 * (8 + 16));
  in.diffusion_gradient = true;
  EXPECT_EQ(estimate_memory(in).particles - leapfrog, 1000 * (8 + 16 + 104));
  in.diffusion = in.diffusion_gradient = false;
  in.shifting = true;
  EXPECT_EQ(estimate_memory(in).particles - leapfrog, 1000 * 32);
}

// A wall particle: sph::Particles 85 and the force evaluator's sorted copy and grid 32; with
// walls the evaluator's wall grid doubles the cells' cost, and laying them costs a
// clearance grid of 8 bytes a cell.
TEST(MemoryEstimate, CountsWallParticlesTheirGridAndTheirClearanceGrid) {
  MemoryInputs in = fluid_only(1000, 300);
  const MemoryEstimate dry = estimate_memory(in);
  in.wall_particles = 500;
  in.clearance_cells = 4000;
  const MemoryEstimate walled = estimate_memory(in);
  EXPECT_EQ(walled.particles - dry.particles, 500 * 117);
  EXPECT_EQ(walled.grid, 2 * dry.grid);
  EXPECT_EQ(walled.setup - dry.setup, 500 * 120 + 4000 * 8);
  // A clearance grid far finer than the fluid's (a tiny walls.cutoff) makes laying the peak.
  in.clearance_cells = std::int64_t{1} << 30;
  const MemoryEstimate fine = estimate_memory(in);
  EXPECT_EQ(fine.peak(), fine.base + fine.setup);
}

// Frames: a fixed part, 50 bytes a pixel (the field's sums 24, the RGBA8 target 4, read-back
// 4, six RGB frames in flight 18) and the particles' data: for the field the splats' 16 a
// particle (the sums are added on the CPU), for the particles' discs 240 a particle.
TEST(MemoryEstimate, CountsFramesByPixelAndByParticle) {
  MemoryInputs in = fluid_only(10000, 0);
  in.frame_width = 800;
  in.frame_height = 600;
  EXPECT_EQ(estimate_memory(in).frames, 0);  // no frames asked for
  in.render = true;
  const std::int64_t field = estimate_memory(in).frames;
  in.frame_width = 1600;
  EXPECT_EQ(estimate_memory(in).frames - field, 800 * 600 * 50);
  in.frame_width = 800;
  in.fluid_particles = 20000;
  // per particle: the splats' instance data (16) and the render thread's three snapshots
  // (3 x 57)
  EXPECT_EQ(estimate_memory(in).frames - field, 10000 * (16 + 3 * 57));
  in.fluid_particles = 10000000;
  const std::int64_t many = estimate_memory(in).frames;
  in.fluid_particles = 11000000;
  EXPECT_EQ(estimate_memory(in).frames - many, 1000000 * (16 + 3 * 57));  // no cap, no bins
  in.particle_frames = true;
  const std::int64_t discs = estimate_memory(in).frames;
  in.fluid_particles = 10000000;
  EXPECT_EQ(discs - estimate_memory(in).frames, 1000000 * (240 + 3 * 57));
}

// Files encoded whole: a VTK file 348 bytes a particle (fluid and walls), a checkpoint 255;
// they are written one at a time, so the larger counts.
TEST(MemoryEstimate, CountsTheLargerOfTheVtkAndCheckpointEncodings) {
  MemoryInputs in = fluid_only(1000, 0);
  in.wall_particles = 200;
  in.vtk = true;
  EXPECT_EQ(estimate_memory(in).output, 1200 * 348);
  in.checkpoint = true;
  EXPECT_EQ(estimate_memory(in).output, 1200 * 348);
  in.vtk = false;
  EXPECT_EQ(estimate_memory(in).output, 1200 * 255);
}

/// The inputs the layout check of load_scene sees for a shipped scene with overrides.
MemoryInputs inputs_of(const std::string& name, const std::vector<std::string>& overrides) {
  MemoryInputs in;
  sph::scene::load_scene(sph::testing::scene_path(name), overrides,
                         [&](const sph::scene::Scene& scene, const sph::LatticeLayout& layout) {
                           in = sph::app::memory_inputs(scene, layout);
                         });
  return in;
}

// From the scene: the lattice's sites, the grid's cells of width h, the frame, the walls
// laid along the sides (round(L / spacing) each) and the clearance grid (cells of width r0).
TEST(MemoryEstimate, InputsComeFromTheSceneAndTheParticlesLaid) {
  // taylor_green_plain at dx = 0.01: 100 x 116 hex sites, h = 0.015, 66 x 66 cells, 512 x 512.
  const MemoryInputs tg = inputs_of("taylor_green_plain", {"particles.spacing=0.01"});
  EXPECT_EQ(tg.fluid_particles, 100 * 116);
  EXPECT_EQ(tg.grid_cells, 66 * 66);
  EXPECT_EQ(tg.wall_particles, 0);
  EXPECT_EQ(tg.clearance_cells, 0);
  EXPECT_EQ(tg.frame_width, 512);
  EXPECT_EQ(tg.frame_height, 512);
  EXPECT_EQ(tg.step_copies, 2);
  EXPECT_FALSE(tg.viscosity);
  EXPECT_FALSE(tg.diffusion);
  EXPECT_FALSE(tg.particle_frames);
  EXPECT_FALSE(tg.render || tg.vtk || tg.checkpoint);  // the command line's

  // dam_break: a 0.5 x 0.25 tank at dx = 0.002 (250 x 125 sites, h = 0.0026: 192 x 96
  // cells), walls every 0.001 on four sides (2 x 500 + 2 x 250), r0 = 0.002 (250 x 125);
  // leapfrog with continuity density keeps 3 values, and viscosity is on.
  MemoryInputs dam = inputs_of("dam_break_repulsive", {});
  EXPECT_EQ(dam.fluid_particles, 250 * 125);
  EXPECT_EQ(dam.grid_cells, 192 * 96);
  EXPECT_EQ(dam.wall_particles, 1500);
  EXPECT_EQ(dam.clearance_cells, 250 * 125);
  EXPECT_EQ(dam.step_copies, 3);
  EXPECT_TRUE(dam.viscosity);
  EXPECT_TRUE(dam.diffusion);  // Fourtakas's form: no gradients
  EXPECT_FALSE(dam.diffusion_gradient);
  EXPECT_TRUE(dam.particle_frames);
  // Once laid: the column's 50 x 100 fluid particles, and the walls as counted.
  sph::scene::Scene scene = sph::scene::load_scene(sph::testing::scene_path("dam_break_repulsive"));
  sph::app::count_particles(dam, sph::scene::make_particles(scene));
  EXPECT_EQ(dam.fluid_particles, 50 * 100);
  EXPECT_EQ(dam.wall_particles, 1500);
}

// A hostile spacing gives a huge estimate, not an overflow: refused at both stages.
TEST(MemoryEstimate, HostileSizesGiveAHugeEstimateNotAnOverflow) {
  MemoryInputs in = inputs_of("dam_break_repulsive", {});
  in.wall_particles = 1000000000000000;  // as walls.spacing = 1e-300 gives (the cap, 1e15)
  in.clearance_cells = std::int64_t{1} << 50;
  in.fluid_particles = std::int64_t{1} << 40;
  in.render = in.vtk = true;
  const MemoryEstimate e = estimate_memory(in);
  EXPECT_GT(e.peak(), std::int64_t{1} << 55);
  MemoryInputs extreme = in;  // counts beyond any scene's are taken at the cap, 1e15
  extreme.fluid_particles = extreme.wall_particles = extreme.grid_cells =
      std::numeric_limits<std::int64_t>::max();
  extreme.step_copies = std::numeric_limits<int>::max();
  EXPECT_GT(estimate_memory(extreme).peak(), e.peak());
  const sph::app::AvailableMemory machine{std::int64_t{16} << 30, "MemAvailable"};
  const std::string laying = sph::app::setup_memory_refusal(in, machine);
  EXPECT_NE(laying.find("1000000000000000 wall particles, which need about"), std::string::npos)
      << laying;
  EXPECT_NE(laying.find("to lay (with a grid of 1125899906842624 cells"), std::string::npos)
      << laying;
  const std::string refusal = sph::app::memory_refusal(in, machine);
  EXPECT_NE(refusal.find("16.0 GiB available (MemAvailable)"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("frames"), std::string::npos) << refusal;
  // Where the machine's memory is unknown, nothing is refused; a small run fits.
  EXPECT_EQ(sph::app::memory_refusal(in, std::nullopt), "");
  EXPECT_EQ(sph::app::memory_refusal(fluid_only(1000, 10), machine), "");
  EXPECT_EQ(sph::app::setup_memory_refusal(fluid_only(1000, 10), machine), "");
}

}  // namespace

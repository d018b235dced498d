// sph-render --resume end to end: a run resumed from its checkpoint ends bit-identical to the
// run that never stopped (CSV, every particle dump, .vtp file and frame, byte for byte) for
// every integrator and both density methods; outputs written after the checkpoint are
// dropped and rewritten; a truncated, corrupt or other-version checkpoint, or a folder that
// does not match it, is refused with exit 2 and leaves the folder as it was.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::read_file;
using sph::testing::run_cli;

// 700 particles, 40 steps (t = 0.06); a checkpoint every 0.025 lands at steps 17 and 34.
// Rows every 3 steps, dumps and .vtp every 10, small frames every 0.005.
std::string base_args(const std::string& integrator, const std::string& density) {
  return sph::testing::scene_path("taylor_green_plain") +
         " --steps 40 --set particles.spacing=0.04 --set time.integrator=" + integrator +
         " --set fluid.density=" + density +
         " --set output.csv_every=3 --dump-every 10 --vtk-every 10 --set output.fps=200"
         " --set output.width=128 --set output.height=128 --no-plot --quiet";
}

/// Every file under `dir` (relative name -> bytes), but the checkpoint and run.json.
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = fs::relative(entry.path(), dir).string();
    if (name == "checkpoint.bin" || name == "run.json") continue;
    files[name] = read_file(entry.path());
  }
  return files;
}

void expect_same_outputs(const fs::path& a, const fs::path& b, const std::string& what) {
  const auto left = outputs(a);
  const auto right = outputs(b);
  for (const auto& [name, bytes] : left) {
    const auto other = right.find(name);
    if (other == right.end()) {
      ADD_FAILURE() << what << ": " << name << " missing after the resume";
    } else {
      EXPECT_TRUE(bytes == other->second) << what << ": " << name << " differs";
    }
  }
  for (const auto& [name, bytes] : right) {
    EXPECT_TRUE(left.count(name)) << what << ": " << name << " only in the resumed run";
  }
  EXPECT_TRUE(left.count("diagnostics.csv")) << what;
}

/// The step a resume said it continued from ("resuming at step N").
long resumed_step(const std::string& output) {
  const auto at = output.find("resuming at step ");
  return at == std::string::npos ? -1 : std::stol(output.substr(at + 17));
}

// The run goes on past its last checkpoint (step 34) to step 40 and completes; resuming it
// recomputes steps 35..40. The later outputs are first damaged (a junk CSV row, a
// rewritten dump, a deleted frame), so the resume must drop and rewrite all of them.
TEST(Resume, BitIdenticalToAnUninterruptedRunForEveryIntegratorAndDensityMethod) {
  for (const std::string integrator :
       {"euler", "modified_euler", "predictor_corrector", "leapfrog"}) {
    for (const std::string density : {"summation", "continuity"}) {
      const std::string what = integrator + " / " + density;
      const fs::path straight = sph::testing::fresh_dir("resume", integrator + "_" + density);
      const fs::path resumed = sph::testing::fresh_dir("resume", integrator + "_" + density + "_r");
      const auto a = run_cli(base_args(integrator, density) + " --out " + straight.string());
      ASSERT_EQ(a.exit_code, 0) << what << ": " << a.output;
      const auto b = run_cli(base_args(integrator, density) + " --out " + resumed.string() +
                             " --checkpoint-every 0.025");
      ASSERT_EQ(b.exit_code, 0) << what << ": " << b.output;
      ASSERT_TRUE(fs::exists(resumed / "checkpoint.bin")) << what;
      EXPECT_FALSE(fs::exists(straight / "checkpoint.bin")) << what;

      std::ofstream(resumed / "diagnostics.csv", std::ios::app) << "999,junk\n";
      std::ofstream(resumed / "particles" / "particles_000040.csv") << "junk\n";
      fs::remove(resumed / "frames" / "frame_000011.png");

      const auto c = run_cli("--resume " + resumed.string() + " --no-plot");
      ASSERT_EQ(c.exit_code, 0) << what << ": " << c.output;
      EXPECT_EQ(resumed_step(c.output), 34) << what << ": " << c.output;
      expect_same_outputs(straight, resumed, what);
      const auto files = outputs(straight);
      for (const char* file : {"particles/particles_000040.csv", "vtk/particles_000040.vtp",
                               "particles.pvd", "frames/frame_000012.png"}) {
        EXPECT_TRUE(files.count(file)) << what << ": " << file;
      }
      const std::string summary = read_file(resumed / "run.json");
      EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << what;
      EXPECT_NE(summary.find("\"steps\": 40,"), std::string::npos) << what;
    }
  }
}

/// Runs `scene` for `steps` steps straight and, in a second folder, with checkpoints every
/// `checkpoint_every` of simulated time, resumes the second from its last checkpoint, and
/// expects the two folders to hold the same files, bit for bit, the last dump included.
void expect_resume_bit_identical(const std::string& name, const std::string& extra, int steps,
                                 const std::string& checkpoint_every) {
  const std::string scene = sph::testing::scene_path(name);
  ASSERT_TRUE(fs::exists(scene)) << scene;
  const std::string args = scene + " --steps " + std::to_string(steps) +
                           " --dump-every 20 --no-render --no-plot --quiet" + extra;
  const fs::path straight = sph::testing::fresh_dir("resume", name);
  const fs::path resumed = sph::testing::fresh_dir("resume", name + "_r");
  ASSERT_EQ(run_cli(args + " --out " + straight.string()).exit_code, 0);
  const auto b =
      run_cli(args + " --out " + resumed.string() + " --checkpoint-every " + checkpoint_every);
  ASSERT_EQ(b.exit_code, 0) << b.output;
  ASSERT_TRUE(fs::exists(resumed / "checkpoint.bin"));
  const auto c = run_cli("--resume " + resumed.string() + " --no-plot");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_GT(resumed_step(c.output), 0) << c.output;
  EXPECT_LT(resumed_step(c.output), steps) << c.output;
  expect_same_outputs(straight, resumed, name);
  char last[64];
  std::snprintf(last, sizeof last, "particles/particles_%06d.csv", steps);
  EXPECT_TRUE(outputs(straight).count(last)) << name;
}

// Walls and gravity (the fixed wall particles share the arrays, and the dam-break scene's
// adaptive step depends on the restored accelerations): the same bit-identity.
TEST(Resume, BitIdenticalWithWallsAndGravity) {
  expect_resume_bit_identical("dam_break_repulsive", "", 60, "0.001");
}

// Generalised walls (their particles beyond the box's edges, a sliding lid, their pressure
// and velocity extrapolated afresh at every evaluation): the same bit-identity.
TEST(Resume, BitIdenticalWithGeneralisedWalls) {
  expect_resume_bit_identical("lid_driven_cavity", " --set particles.spacing=0.04", 60, "0.05");
}

// Particle shifting carries nothing from step to step (the shift and its correction are
// recomputed from the restored arrays), so a resumed shifted run is bit-identical too.
TEST(Resume, BitIdenticalWithParticleShifting) {
  expect_resume_bit_identical("taylor_green_shifted", " --set particles.spacing=0.04", 40, "0.03");
}

struct Damage {
  const char* name;
  void (*apply)(std::string& bytes);
  const char* message;
};

// Each kind of bad checkpoint: exit 2, a message that says what is wrong, and every file of
// the folder (the damaged checkpoint included) exactly as it was.
TEST(Resume, BadCheckpointIsRefusedAndChangesNothing) {
  const fs::path dir = sph::testing::fresh_dir("resume", "refused");
  const auto first = run_cli(base_args("leapfrog", "summation") + " --out " + dir.string() +
                             " --checkpoint-every 0.025");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string good = read_file(dir / "checkpoint.bin");
  const Damage damages[] = {
      {"truncated", [](std::string& b) { b.resize(b.size() / 2); }, "truncated checkpoint"},
      {"corrupt", [](std::string& b) { b[b.size() / 2] ^= 0x40; }, "checksum mismatch"},
      {"other version",
       [](std::string& b) {
         const std::uint32_t version = 99;
         std::memcpy(b.data() + 8, &version, sizeof version);
       },
       "format version 99"},
      {"not a checkpoint", [](std::string& b) { b = "hello\n"; }, "not an sph2d checkpoint"},
  };
  for (const Damage& d : damages) {
    std::string bytes = good;
    d.apply(bytes);
    std::ofstream(dir / "checkpoint.bin", std::ios::binary | std::ios::trunc) << bytes;
    const auto before = outputs(dir);
    const auto r = run_cli("--resume " + dir.string() + " --no-plot --quiet");
    EXPECT_EQ(r.exit_code, 2) << d.name << ": " << r.output;
    EXPECT_NE(r.output.find(d.message), std::string::npos) << d.name << ": " << r.output;
    EXPECT_NE(r.output.find("checkpoint.bin"), std::string::npos) << d.name << ": " << r.output;
    EXPECT_TRUE(outputs(dir) == before) << d.name;
    EXPECT_EQ(read_file(dir / "checkpoint.bin"), bytes) << d.name;
  }

  // A good checkpoint in a folder whose CSV is not its run's.
  std::ofstream(dir / "checkpoint.bin", std::ios::binary | std::ios::trunc) << good;
  std::ofstream(dir / "diagnostics.csv", std::ios::trunc) << "step,time\n0,0\n";
  const auto before = outputs(dir);
  const auto r = run_cli("--resume " + dir.string() + " --no-plot --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not the run it belongs to"), std::string::npos) << r.output;
  EXPECT_TRUE(outputs(dir) == before);

  fs::remove(dir / "checkpoint.bin");
  const auto missing = run_cli("--resume " + dir.string() + " --quiet");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("cannot read checkpoint"), std::string::npos) << missing.output;
}

// --resume takes the run as it was: options that would change it are refused up front.
TEST(Resume, OptionsThatWouldChangeTheRunAreRefused) {
  const std::vector<std::string> extras{"--set time.cfl=0.1",
                                        "--out /tmp/x",
                                        "--no-render",
                                        "--dump-every 3",
                                        "--force",
                                        "--vtk-every 2",
                                        sph::testing::scene_path("taylor_green")};
  for (const std::string& extra : extras) {
    const auto r = run_cli("--resume /nonexistent " + extra);
    EXPECT_EQ(r.exit_code, 2) << extra << ": " << r.output;
    EXPECT_NE(r.output.find("cannot be given with it"), std::string::npos) << r.output;
  }
}

}  // namespace

namespace {

// The options of this area are documented in --help.
TEST(Resume, HelpDocumentsTheOptions) {
  const auto r = run_cli("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option :
       {"--resume", "--checkpoint-every", "--vtk-every", "checkpoint.bin", "particles.pvd"}) {
    EXPECT_NE(r.output.find(option), std::string::npos) << option;
  }
}

}  // namespace

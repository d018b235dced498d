// Every input the checkpoint fuzzer ever found a crash with (tests/fuzz-regressions/checkpoint/,
// one file each, named after what it broke) and the seeds it starts from, replayed through
// the fuzz harness (tests/fuzz/checkpoint_fuzz.cpp) in the normal build: each must come back
// without a crash.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "scene/scene.hpp"
#include "sph/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int replay(const std::string& bytes) {
  return LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

TEST(CheckpointFuzzRegressions, EveryFoundCrashInputRunsClean) {
  const fs::path dir = fs::path(SPH_SOURCE_DIR) / "tests" / "fuzz-regressions" / "checkpoint";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_EQ(replay(read_bytes(entry.path())), 0);
    ++count;
  }
  EXPECT_GT(count, 0);
  RecordProperty("inputs", count);
}

// The seed is a real checkpoint of the current format (sph-render --checkpoint-every on a
// coarse Taylor-Green vortex): the harness accepts it, restores a Simulation and steps it.
TEST(CheckpointFuzzRegressions, SeedIsACurrentCheckpoint) {
  const fs::path seed = fs::path(SPH_SOURCE_DIR) / "tests" / "fuzz-regressions" / "checkpoint" /
                        "seed_taylor_green.bin";
  const std::string bytes = read_bytes(seed);
  ASSERT_FALSE(bytes.empty()) << seed;
  sph::io::Checkpoint checkpoint = sph::io::decode_checkpoint(bytes, seed);
  sph::scene::Scene scene = sph::scene::parse_scene(checkpoint.scene_toml, seed);
  scene.sim.smoothing_length = checkpoint.smoothing_length;
  const std::int64_t steps = checkpoint.state.steps;
  EXPECT_GT(steps, 0);
  sph::Simulation simulation(scene.sim, std::move(checkpoint.state));
  EXPECT_EQ(simulation.step(), sph::StepStatus::ok);
  EXPECT_EQ(simulation.step_count(), steps + 1);
  EXPECT_EQ(replay(bytes), 0);
}

}  // namespace

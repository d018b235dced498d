// SIGINT and SIGTERM sent to a real sph-render process: it finishes the step in flight,
// writes the CSV row, dump and frame of that state and a checkpoint, says "interrupted" in
// run.json and exits 130 (143); resuming it gives what the uninterrupted run gives, byte
// for byte. A second SIGINT ends it at once without corrupting any finished file.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::CliProcess;
using sph::testing::count_lines;
using sph::testing::read_file;
using sph::testing::run_cli;

// Long enough (t_end = 1000) that only a signal stops it; rows every 4 steps so that the
// interrupted state's own row is an extra one the resume must drop.
std::vector<std::string> long_run(const fs::path& out) {
  return {sph::testing::scene_path("taylor_green"),
          "--out",
          out.string(),
          "--set",
          "particles.spacing=0.04",
          "--set",
          "time.t_end=1000",
          "--set",
          "output.csv_every=4",
          "--dump-every",
          "25",
          "--set",
          "output.fps=100",
          "--set",
          "output.width=128",
          "--set",
          "output.height=128",
          "--no-plot",
          "--quiet"};
}

std::string joined(const std::vector<std::string>& args) {
  std::string text;
  for (const auto& a : args)
    text += " '" + a + "'";
  return text;
}

// The top-level integer `key` of run.json, -1 if it has none.
long json_integer(const std::string& summary, const std::string& key) {
  const auto json = nlohmann::json::parse(summary);
  return json.contains(key) ? json[key].get<long>() : -1;
}

/// Starts the long run and waits until it has written `rows` CSV rows.
void start_and_wait(CliProcess& process, const fs::path& out, int rows) {
  ASSERT_TRUE(sph::testing::wait_for(
      [&] { return count_lines(read_file(out / "diagnostics.csv")) > rows; }, 120.0))
      << "the run did not get going";
  (void)process;
}

std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(entry.path(), dir).string();
    if (entry.is_regular_file() && name != "checkpoint.bin" && name != "run.json") {
      files[name] = read_file(entry.path());
    }
  }
  return files;
}

TEST(Interrupt, SigintWritesACheckpointThatResumesBitIdentically) {
  const fs::path out = sph::testing::fresh_dir("interrupt", "sigint");
  CliProcess process(long_run(out), out.string() + ".log");
  start_and_wait(process, out, 30);
  process.signal_it(SIGINT);
  EXPECT_EQ(process.wait(), 130) << read_file(out.string() + ".log");

  const std::string summary = read_file(out / "run.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"message\": \"SIGINT\""), std::string::npos) << summary;
  const long steps = json_integer(summary, "steps");
  ASSERT_GT(steps, 0);
  ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));
  // The interrupted state's dump and (with csv_every = 4) its own last row were written.
  EXPECT_TRUE(fs::exists(out / "particles" / ("particles_" + [&] {
                           std::ostringstream s;
                           s.width(6);
                           s.fill('0');
                           s << steps;
                           return s.str();
                         }() + ".csv")));
  const std::string csv = read_file(out / "diagnostics.csv");
  EXPECT_EQ(csv.substr(csv.rfind('\n', csv.size() - 2) + 1, std::to_string(steps).size() + 1),
            std::to_string(steps) + ",");

  // Resume to 25 steps past the interruption; the straight run stops there too.
  const long end = steps + 25;
  const auto resumed =
      run_cli("--resume " + out.string() + " --steps " + std::to_string(end) + " --no-plot");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming at step " + std::to_string(steps)), std::string::npos)
      << resumed.output;
  const fs::path straight = sph::testing::fresh_dir("interrupt", "straight");
  const auto a = run_cli(joined(long_run(straight)) + " --steps " + std::to_string(end));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto left = outputs(straight);
  const auto right = outputs(out);
  EXPECT_EQ(left.size(), right.size());
  for (const auto& [name, bytes] : left) {
    const auto other = right.find(name);
    ASSERT_NE(other, right.end()) << name;
    EXPECT_TRUE(bytes == other->second) << name << " differs";
  }
  EXPECT_NE(read_file(out / "run.json").find("\"status\": \"completed\""), std::string::npos);
}

TEST(Interrupt, SigtermExits143WithACheckpoint) {
  const fs::path out = sph::testing::fresh_dir("interrupt", "sigterm");
  CliProcess process(long_run(out), out.string() + ".log");
  start_and_wait(process, out, 10);
  process.signal_it(SIGTERM);
  EXPECT_EQ(process.wait(), 143) << read_file(out.string() + ".log");
  const std::string summary = read_file(out / "run.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"message\": \"SIGTERM\""), std::string::npos) << summary;
  const long steps = json_integer(summary, "steps");
  const auto resumed = run_cli("--resume " + out.string() + " --steps " +
                               std::to_string(steps + 1) + " --no-plot --quiet");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
}

// Two SIGINTs back to back: the second exits at once (130), mid-step or mid-write. What is
// there is whole: complete CSV rows, complete dumps, a run.json that ends, and a checkpoint
// that is either absent or good.
TEST(Interrupt, SecondSigintExitsAtOnceLeavingFinishedFilesWhole) {
  const fs::path out = sph::testing::fresh_dir("interrupt", "twice");
  CliProcess process(long_run(out), out.string() + ".log");
  start_and_wait(process, out, 20);
  process.signal_it(SIGINT);
  process.signal_it(SIGINT);
  EXPECT_EQ(process.wait(), 130) << read_file(out.string() + ".log");

  const std::string csv = read_file(out / "diagnostics.csv");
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
  const long particles = json_integer(summary, "particles");
  for (const auto& entry : fs::directory_iterator(out / "particles")) {
    if (entry.path().extension() != ".csv") continue;
    EXPECT_EQ(count_lines(read_file(entry.path())), particles + 1) << entry.path();
  }
  if (fs::exists(out / "checkpoint.bin")) {
    const auto resumed =
        run_cli("--resume " + out.string() + " --steps " +
                std::to_string(json_integer(summary, "steps") + 400) + " --no-plot --quiet");
    EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  }
}

}  // namespace

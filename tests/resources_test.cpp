// Hostile resources: an output folder that cannot be created, a disk that fills (imitated
// with a file-size limit, RLIMIT_FSIZE, under which write() fails with EFBIG), and a scene
// asking for more particles than the memory holds. Each ends with a clear message and its
// exit code (4 for output, 2 for the scene), and what was written before stays whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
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

}  // namespace

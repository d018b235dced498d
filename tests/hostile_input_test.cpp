// sph-render against hostile input, run as a real process: folder and scene names that a
// shell would read as commands, video names that point at the run's own files or outside
// the folder, a second run on a folder in use, render names that --force must not pay for,
// a missing ffmpeg, a signal while the video is encoded, and a failure after run.json was
// first written. Nothing is written or removed outside --out; exit 2 changes nothing.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using sph::testing::CliProcess;
using sph::testing::read_file;
using sph::testing::run_cli;
using sph::testing::scene_path;

fs::path fresh_dir(const std::string& name) {
  return sph::testing::fresh_dir("hostile", name);
}

/// Runs sph-render with `args` (no shell) to the end; returns the exit status.
int run_args(const std::vector<std::string>& args, const fs::path& log) {
  CliProcess process(args, log);
  return process.wait();
}

/// Every file under `dir` (relative name -> bytes).
std::map<std::string, std::string> files(const fs::path& dir) {
  std::map<std::string, std::string> all;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) all[fs::relative(entry.path(), dir).string()] = read_file(entry);
  }
  return all;
}

/// Sets an environment variable for the scope (children started meanwhile inherit it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      setenv(name_, old_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// A folder holding a stand-in `ffmpeg` (first on PATH) that writes its output file and
/// then, by $FAKE_FFMPEG: "hang" sleeps (as a long encoding would), "fail" exits 1, else 0.
fs::path fake_ffmpeg_dir() {
  const fs::path dir = fs::path(SPH_BINARY_DIR) / "hostile_out" / "fake-ffmpeg";
  fs::create_directories(dir);
  std::ofstream(dir / "ffmpeg") << "#!/bin/sh\n"
                                   "for last; do :; done\n"
                                   "echo partial > \"$last\"\n"
                                   "case \"$FAKE_FFMPEG\" in\n"
                                   "  hang) exec sleep 60 ;;\n"
                                   "  fail) exit 1 ;;\n"
                                   "esac\n";
  fs::permissions(dir / "ffmpeg", fs::perms::owner_all, fs::perm_options::replace);
  return dir;
}

std::vector<std::string> video_run(const fs::path& out) {
  return {scene_path("taylor_green"),
          "--out",
          out.string(),
          "--steps",
          "6",
          "--video",
          "--set",
          "particles.spacing=0.05",
          "--set",
          "output.fps=400",
          "--set",
          "output.width=64",
          "--set",
          "output.height=64",
          "--set",
          "output.video_name=clip.mp4",
          "--no-plot",
          "--quiet"};
}

bool has_partial_file(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().find(".partial-") != std::string::npos) return true;
  }
  return false;
}

// An --out folder and a scene file whose names hold an apostrophe and ";touch FILE;": the
// helpers get them as arguments, not as shell text, so the chart and the video are made
// and no FILE appears, here or in the current folder.
TEST(Hostile, ShellTextInNamesIsNeverRun) {
  const fs::path base = fresh_dir("names");
  fs::create_directories(base);
  const std::string evil = "it's;touch hostile_FILE;'x";
  const fs::path scene_file = base / (evil + ".toml");
  fs::copy_file(scene_path("taylor_green"), scene_file);
  const fs::path out = base / ("o" + evil);
  const fs::path cwd_file = fs::current_path() / "hostile_FILE";
  fs::remove(cwd_file);
  ASSERT_EQ(run_args({scene_file.string(), "--out", out.string(), "--steps", "2", "--no-render",
                      "--quiet"},
                     base / "names.log"),
            0)
      << read_file(base / "names.log");
  EXPECT_TRUE(fs::exists(out / "diagnostics.png")) << read_file(base / "names.log");
  // The video through make-video.sh, with the folder's name as it is.
  const fs::path video_out = base / ("v" + evil);
  ASSERT_EQ(run_args(video_run(video_out), base / "video.log"), 0) << read_file(base / "video.log");
  EXPECT_GT(fs::file_size(video_out / "clip.mp4"), 0u);
  EXPECT_FALSE(fs::exists(cwd_file));
  for (const auto& entry : fs::recursive_directory_iterator(base)) {
    EXPECT_NE(entry.path().filename(), "hostile_FILE") << entry.path();
  }
}

// A video name that is one of the run's files, or a path, is refused (exit 2) before the
// folder is touched: --force does not cost the old run its CSV.
TEST(Hostile, VideoNameMustBeAPlainNewFileInTheFolder) {
  const fs::path out = fresh_dir("video_name");
  ASSERT_EQ(run_cli(scene_path("taylor_green") + " --out " + out.string() +
                    " --steps 1 --no-render --no-plot --quiet")
                .exit_code,
            0);
  const auto before = files(out);
  for (const std::string name : {"diagnostics.csv", "run.json", "../escape.mp4", "frames"}) {
    const auto r =
        run_cli(scene_path("taylor_green") + " --out " + out.string() +
                " --force --video --steps 1 --no-plot --quiet --set output.video_name=" + name);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find("output.video_name"), std::string::npos) << r.output;
    EXPECT_TRUE(files(out) == before) << name << ": the folder changed";
  }
  EXPECT_FALSE(fs::exists(out.parent_path() / "escape.mp4"));
}

// --resume removes DIR/<video_name> only when the checkpointed run asked for a video: a
// user's file of that name in a run without --video stays.
TEST(Hostile, ResumeLeavesAVideoItDidNotMake) {
  const fs::path out = fresh_dir("resume_video");
  ASSERT_EQ(run_cli(scene_path("taylor_green") + " --out " + out.string() +
                    " --steps 40 --set particles.spacing=0.04 --checkpoint-every 0.025"
                    " --no-render --no-plot --quiet")
                .exit_code,
            0);
  std::ofstream(out / "taylor_green.mp4") << "mine\n";
  const auto r = run_cli("--resume " + out.string() + " --no-plot --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(out / "taylor_green.mp4"), "mine\n");
}

// Two processes on one folder: while the first runs, a second run with --force, and a
// --resume, are refused with exit 2 naming the first one's pid, and change nothing the
// first one has written.
TEST(Hostile, FolderInUseIsRefusedNamingThePid) {
  const fs::path out = fresh_dir("in_use");
  CliProcess first({scene_path("taylor_green"), "--out", out.string(), "--set",
                    "particles.spacing=0.04", "--set", "time.t_end=1000", "--checkpoint-every",
                    "0.01", "--no-render", "--no-plot", "--quiet"},
                   out.string() + ".log");
  ASSERT_TRUE(sph::testing::wait_for([&] { return fs::exists(out / "checkpoint.bin"); }, 120.0));
  const std::string pid = "pid " + std::to_string(first.pid());
  const std::string dump = read_file(out / "particles" / "particles_000000.csv");
  for (const std::string& args :
       {scene_path("taylor_green") + " --out " + out.string() + " --force --steps 1 --no-render",
        scene_path("taylor_green") + " --out " + out.string() + " --steps 1 --no-render",
        "--resume " + out.string() + " --steps 100000"}) {
    const auto r = run_cli(args + " --no-plot --quiet");
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(pid), std::string::npos) << r.output;
  }
  EXPECT_EQ(read_file(out / "particles" / "particles_000000.csv"), dump);
  first.signal_it(SIGINT);
  EXPECT_EQ(first.wait(), 130) << read_file(out.string() + ".log");
  // Released: the folder can be resumed now.
  const auto resumed = run_cli("--resume " + out.string() + " --steps 1 --no-plot --quiet");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
}

// Render settings the renderer does not know are refused (exit 2) before --force removes
// anything: the earlier run's files stay as they were.
TEST(Hostile, BadRenderNamesWithForceKeepTheOldRun) {
  const fs::path out = fresh_dir("bad_render");
  ASSERT_EQ(run_cli(scene_path("taylor_green") + " --out " + out.string() +
                    " --steps 1 --no-render --no-plot --quiet")
                .exit_code,
            0);
  const auto before = files(out);
  for (const std::string bad :
       {"--set output.colormap=nope", "--color nope", "--mode nope", "--set output.color=nope"}) {
    const auto r = run_cli(scene_path("taylor_green") + " --out " + out.string() +
                           " --force --steps 1 --no-plot --quiet " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_TRUE(files(out) == before) << bad << ": the folder changed";
  }
}

// A video asked for without ffmpeg on PATH is refused before the run (exit 2, no folder).
TEST(Hostile, MissingFfmpegIsFoundBeforeTheRun) {
  const fs::path out = fresh_dir("no_ffmpeg");
  const auto r = sph::testing::run_shell("PATH=/nonexistent " + std::string(SPH_RENDER_EXE) + " " +
                                         scene_path("taylor_green") + " --out " + out.string() +
                                         " --video --steps 1 --no-plot --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("ffmpeg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// SIGINT or SIGTERM while the video is encoded: the encoder is stopped, sph-render exits
// 130 / 143, run.json says "interrupted", neither the video nor its temporary is left, and
// the checkpoint is written (as in every phase of an interrupted run): --resume then makes
// the video, with the real FFmpeg.
TEST(Hostile, SignalDuringVideoEncodingLeavesNoVideoButACheckpoint) {
  const std::string real_path = std::getenv("PATH");
  for (const int signal_number : {SIGINT, SIGTERM}) {
    const fs::path out = fresh_dir("video_signal_" + std::to_string(signal_number));
    {
      const ScopedEnv path("PATH", fake_ffmpeg_dir().string() + ":" + real_path);
      const ScopedEnv mode("FAKE_FFMPEG", "hang");
      CliProcess process(video_run(out), out.string() + ".log");
      ASSERT_TRUE(
          sph::testing::wait_for([&] { return fs::exists(out) && has_partial_file(out); }, 120.0))
          << read_file(out.string() + ".log");
      process.signal_it(signal_number);
      EXPECT_EQ(process.wait(), 128 + signal_number) << read_file(out.string() + ".log");
    }
    const std::string summary = read_file(out / "run.json");
    EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("while encoding the video"), std::string::npos) << summary;
    EXPECT_FALSE(fs::exists(out / "clip.mp4"));
    EXPECT_FALSE(has_partial_file(out));
    EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
    const auto resumed = run_cli("--resume " + out.string() + " --no-plot --quiet");
    EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
    EXPECT_GT(fs::exists(out / "clip.mp4") ? fs::file_size(out / "clip.mp4") : 0u, 0u);
    EXPECT_NE(read_file(out / "run.json").find("\"status\": \"completed\""), std::string::npos);
  }
}

// Folder names that FFmpeg or a script would misread: "-h" (an option), "a%b" (an image
// pattern), "run:1" (a protocol), and one with a newline, given relative to the current
// folder: each run makes its video (and "-h", which the chart's script took for its help,
// its chart), and says "completed".
TEST(Hostile, FolderNamesAreNeverReadAsOptionsPatternsOrProtocols) {
  const fs::path base = fresh_dir("odd_names");
  fs::create_directories(base);
  for (const std::string name : {"-h", "a%b", "run:1", "new\nline"}) {
    std::vector<std::string> args = video_run(base / name);
    args.erase(args.begin() + 2);
    args[1] = "--out=" + name;  // relative to the current folder
    if (name == "-h") std::erase(args, std::string("--no-plot"));
    std::string command = "cd '" + base.string() + "' && '" + SPH_RENDER_EXE + "'";
    for (const std::string& a : args)
      command += " '" + a + "'";
    const auto r = sph::testing::run_shell(command);
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.output;
    const fs::path out = base / name;
    EXPECT_TRUE(fs::exists(out / "clip.mp4") && fs::file_size(out / "clip.mp4") > 0) << name;
    if (name == "-h") {
      EXPECT_TRUE(fs::exists(out / "diagnostics.png")) << name;
    }
    EXPECT_NE(read_file(out / "run.json").find("\"status\": \"completed\""), std::string::npos)
        << name;
  }
}

// The encoder fails: exit 4, run.json says "failed" (never "completed"), no video left.
TEST(Hostile, FailedVideoEncodingSaysFailed) {
  const ScopedEnv path("PATH", fake_ffmpeg_dir().string() + ":" + std::getenv("PATH"));
  const ScopedEnv mode("FAKE_FFMPEG", "fail");
  const fs::path out = fresh_dir("video_fail");
  EXPECT_EQ(run_args(video_run(out), out.string() + ".log"), 4) << read_file(out.string() + ".log");
  const std::string summary = read_file(out / "run.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("make-video.sh exit 1"), std::string::npos) << summary;
  EXPECT_FALSE(fs::exists(out / "clip.mp4"));
  EXPECT_FALSE(has_partial_file(out));
}

// An error after run.json was first written (here the disk fills under the CSV): exit 4,
// and run.json says "failed" with the message, not "running".
TEST(Hostile, ErrorAfterRunJsonSaysFailed) {
  const fs::path out = fresh_dir("csv_full");
  CliProcess process({scene_path("taylor_green"), "--out", out.string(), "--steps", "2000", "--set",
                      "particles.spacing=0.04", "--no-render", "--no-plot", "--quiet"},
                     out.string() + ".log", 100'000);
  EXPECT_EQ(process.wait(), 4);
  const std::string summary = read_file(out / "run.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("diagnostics.csv"), std::string::npos) << summary;
  EXPECT_NE(summary.find("File too large"), std::string::npos) << summary;
}

}  // namespace

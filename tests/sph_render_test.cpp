// The sph-render command called in-process (sph::app::sph_render, the sph_app library):
// argument errors, a short run, a second call in the same process, resume refusals; and
// the pieces it is made of: the option table, the lock on the output folder, the names a
// run may write, the momentum budget and the frame writer's drain before a checkpoint.
#include "app/sph_render.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/helpers.hpp"
#include "app/interrupt.hpp"
#include "app/options.hpp"
#include "io/io_error.hpp"
#include "io/output_dir.hpp"
#include "scene/scene.hpp"
#include "sph/conservation.hpp"

#ifdef SPH_HAVE_RENDER
#include "app/frame_output.hpp"
#endif

namespace {

namespace fs = std::filesystem;

struct Call {
  int exit_code = -1;
  std::string out, err;
};

/// sph_render(args) with stdout and stderr captured.
Call call(const std::vector<std::string>& args) {
  Call c;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  c.exit_code = sph::app::sph_render(args);
  c.out = ::testing::internal::GetCapturedStdout();
  c.err = ::testing::internal::GetCapturedStderr();
  return c;
}

std::string scene(const std::string& name) {
  return std::string(SPH_SOURCE_DIR) + "/assets/scenes/" + name + ".toml";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SPH_BINARY_DIR) / "sph_render_test_out" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Each argument error: exit 2, one line on stderr naming the option, and no folder made.
TEST(SphRender, ArgumentErrorsExitTwoWithOneLine) {
  const fs::path out = fresh_dir("argument_errors");
  const std::string tg = scene("taylor_green");
  const struct {
    std::vector<std::string> args;
    std::string expected;
  } cases[] = {
      {{tg, "--out", out.string(), "--treads", "2"}, "did you mean --threads?"},
      {{tg, "--out", out.string(), "--frobnicate"}, "unknown option '--frobnicate'"},
      {{tg, "--out", out.string(), "--threads", "0"}, "--threads"},
      {{tg, "--out", out.string(), "--threads=-1"}, "--threads"},
      {{tg, "--out", out.string(), "--threads", "1025"}, "from 1 to 1024"},
      {{tg, "--out", out.string(), "--threads", "4294967297"}, "4294967297"},
      {{tg, "--out", out.string(), "--steps", "many"}, "--steps"},
      {{tg}, "--out DIR is required"},
      {{"--out", out.string()}, "no scene file"},
      {{tg, tg, "--out", out.string()}, "more than one scene file"},
  };
  for (const auto& c : cases) {
    const Call r = call(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.expected << ": " << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.expected;
  }
}

// --help: the usage lines, every option with its help, the output files and the exit codes.
TEST(SphRender, HelpIsComplete) {
  const Call r = call({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(call({"-h"}).out, r.out);
  for (const char* piece : {"usage: sph-render SCENE.toml --out DIR",
                            "sph-render --resume DIR",
                            "-o,--out DIR",
                            "--force",
                            "--set KEY=VALUE",
                            "--steps N",
                            "--t-end T",
                            "--threads N",
                            "--dump-every K",
                            "--no-render",
                            "--color Q",
                            "--mode M",
                            "--video",
                            "--no-plot",
                            "-q,--quiet",
                            "--checkpoint-every T",
                            "--resume DIR",
                            "--vtk-every K",
                            "-h,--help",
                            "--version",
                            "diagnostics.csv",
                            "run.json",
                            "checkpoint.bin",
                            "particles.pvd",
                            ".sph-render.lock",
                            "exit codes: 0 completed, 2 bad input",
                            "3 diverged",
                            "130 interrupted (SIGINT)",
                            "143 terminated (SIGTERM)",
                            "bit-identical for any N"}) {
    EXPECT_NE(r.out.find(piece), std::string::npos) << piece;
  }
  const Call v = call({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("sph-render ", 0), 0u) << v.out;
}

// --out=DIR and -o DIR are --out DIR; a later --set of the same key wins over an earlier
// --color (command-line order is kept).
TEST(SphRender, OptionSpellingsAndOrder) {
  const auto a = sph::app::parse_options(
      {"s.toml", "--out=d", "--color", "speed", "--set", "output.color=pressure", "-q"});
  EXPECT_EQ(a.out, "d");
  EXPECT_TRUE(a.quiet);
  ASSERT_EQ(a.overrides.size(), 2u);
  EXPECT_EQ(a.overrides[0], "output.color=speed");
  EXPECT_EQ(a.overrides[1], "output.color=pressure");
  const auto b = sph::app::parse_options({"-o", "d", "s.toml", "--threads", "1024"});
  EXPECT_EQ(b.out, "d");
  EXPECT_EQ(b.scene_file, "s.toml");
  EXPECT_EQ(b.threads, 1024);
}

// An option that takes a value refuses an empty one, in either spelling (--out= and
// --out ""), with a usage error naming the option and exit 2: `--out= -q` used to take the
// next argument, making a run folder named "-q".
TEST(SphRender, EmptyOptionValuesAreUsageErrors) {
  const std::string s = scene("taylor_green");
  for (const std::string option :
       {"--out", "--set", "--steps", "--t-end", "--threads", "--dump-every", "--color",
        "--color-range", "--mode", "--playback", "--checkpoint-every", "--vtk-every"}) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{s, option + "=", "-q", "--out", "d"},
          std::vector<std::string>{s, "--out", "d", option + "=", "-q"},
          std::vector<std::string>{s, "--out", "d", option, "", "-q"}}) {
      SCOPED_TRACE(args[1] + " " + args[2] + " " + args[3]);
      try {
        const auto o = sph::app::parse_options(args);
        ADD_FAILURE() << "accepted; out = '" << o.out.string() << "'";
      } catch (const sph::app::UsageError& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("empty"), std::string::npos) << message;
        EXPECT_NE(message.find(option), std::string::npos) << message;
      }
    }
  }
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--resume=", "-q"}, std::vector<std::string>{"--resume", ""},
        std::vector<std::string>{s, "-o", "", "-q"}}) {
    EXPECT_THROW(sph::app::parse_options(args), sph::app::UsageError) << args[0];
  }
  // In the command: exit 2, one line, and no folder "-q" (nor any) made.
  const fs::path dir = fresh_dir("empty_out");
  fs::create_directories(dir);
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  const Call r = call({s, "--out=", "-q", "--steps", "1", "--no-render", "--no-plot"});
  fs::current_path(before);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(dir)) << "a folder was made";
}

// A video FFmpeg cannot encode is refused before the run, at exit 2 naming the keys: the rate
// is make-video.sh's, output.fps / output.playback (playback default max(1, 3 / t_end)), and
// libx264 in MP4 takes 1e-4 .. 1e6 frames a second (run.cpp: measured limits). These used to
// run the whole simulation, then fail in FFmpeg with exit 4.
TEST(SphRender, VideoRatesFfmpegCannotEncodeAreRefusedBeforeTheRun) {
  const std::string s = scene("taylor_green");
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--playback", "1e-300"},
                                                {"--playback", "1e-5"},
                                                {"--set", "output.fps=1e-300"},
                                                {"--t-end", "1e-7"},
                                                {"--playback", "1e6"}}) {
    SCOPED_TRACE(extra[0] + " " + extra[1]);
    const fs::path out = fresh_dir("video_rate");
    std::vector<std::string> args{s, "--out", out.string(), "--video", "--no-plot", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Call r = call(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("output.playback"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("frames a second"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "the run started";
  }
}

// The scene file's absolute path is stored in the checkpoint, which reads at most 4096 bytes
// of it: a longer one is refused when the run starts, before anything is written (it used to
// run, and write a checkpoint that --resume refused).
TEST(SphRender, AScenePathTheCheckpointCannotHoldIsRefusedAtStart) {
  const fs::path top = fresh_dir("long_path");
  fs::create_directories(top);
  const fs::path before = fs::current_path();
  fs::current_path(top);
  // Relative steps: each chdir names one folder, whatever the absolute length.
  std::size_t length = top.string().size();
  const std::string part(200, 'p');
  while (length + part.size() + 1 < 4096 - 16) {
    fs::create_directory(part);
    fs::current_path(part);
    length += part.size() + 1;
  }
  // A last folder that takes the scene file's path 10 bytes past 4096 (the folder's own
  // path stays under it, so that getcwd works).
  const std::string file = "a_scene_file_name.toml";
  const std::string last(4096 + 10 - length - 1 - file.size() - 1, 'q');
  fs::create_directory(last);
  fs::current_path(last);
  std::ofstream(file) << "[time]\nt_end = 0.01\n";
  const Call r = call({file, "--out", "o", "--steps", "1", "--no-render", "--no-plot", "-q"});
  const bool made = fs::exists("o");
  fs::current_path(before);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("4096"), std::string::npos) << r.err;
  EXPECT_FALSE(made) << "the run started";
  std::error_code ignored;
  fs::remove_all(top, ignored);
}

// A short run in-process, twice in one process (no state survives a call): exit 0, the
// CSV's header and rows for steps 0..2, run.json completed; the second folder the same.
TEST(SphRender, ShortRunTwiceInOneProcess) {
  std::string first_csv;
  for (const char* name : {"short_a", "short_b"}) {
    const fs::path out = fresh_dir(name);
    const Call r = call({scene("taylor_green"), "--out", out.string(), "--steps", "2",
                         "--no-render", "--no-plot", "--quiet", "--set", "output.csv_every=1"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string csv = read(out / "diagnostics.csv");
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << name;
    EXPECT_NE(read(out / "run.json").find("\"status\": \"completed\""), std::string::npos);
    if (first_csv.empty()) {
      first_csv = csv;
    } else {
      EXPECT_TRUE(csv == first_csv) << "the second call's CSV differs";
    }
  }
}

// --resume refuses the options that would change the run, before reading anything.
TEST(SphRender, ResumeRefusesOptionsThatChangeTheRun) {
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--set", "time.cfl=0.1"},
                                                {"-o", "/tmp/x"},
                                                {"--video"},
                                                {"--color", "speed"},
                                                {scene("taylor_green")}}) {
    std::vector<std::string> args{"--resume", "/nonexistent"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Call r = call(args);
    EXPECT_EQ(r.exit_code, 2) << extra.front();
    EXPECT_NE(r.err.find("cannot be given with it"), std::string::npos) << r.err;
  }
  // Those it takes get as far as the missing checkpoint.
  const Call r = call({"--resume", "/nonexistent", "--steps", "3", "--threads", "1", "-q"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/checkpoint.bin"), std::string::npos) << r.err;
}

// A signal noted in one run does not stop the next: each scope starts clear, and gives the
// previous handlers back when it ends.
TEST(Interrupt, EachScopeStartsClearAndRestoresTheHandlers) {
  {
    const sph::app::InterruptScope scope;
    EXPECT_EQ(sph::app::interrupt_signal(), 0);
    std::raise(SIGTERM);
    EXPECT_EQ(sph::app::interrupt_signal(), SIGTERM);
  }
  struct sigaction now {};
  sigaction(SIGTERM, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
  const sph::app::InterruptScope again;
  EXPECT_EQ(sph::app::interrupt_signal(), 0);
}

// Helpers get their arguments as they are (no shell reads them), and --quiet sends their
// stdout to /dev/null.
TEST(Helpers, ArgumentsReachTheProgramAsTheyAreAndQuietSilencesIt) {
  const auto echo = sph::app::find_on_path("echo");
  ASSERT_TRUE(echo.has_value());
  ::testing::internal::CaptureStdout();
  const auto loud =
      sph::app::run_helper(*echo, {"it's;touch hostile_helper_FILE;", "$HOME"}, false);
  const std::string printed = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(loud.status, 0);
  EXPECT_EQ(printed, "it's;touch hostile_helper_FILE; $HOME\n");
  EXPECT_FALSE(fs::exists("hostile_helper_FILE"));
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(sph::app::run_helper(*echo, {"quiet"}, true).status, 0);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(sph::app::run_helper("/nonexistent/program", {}, false).status, 127);
  const auto f = sph::app::find_on_path("false");
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(sph::app::run_helper(*f, {}, false).status, 1);
  EXPECT_FALSE(sph::app::find_on_path("no-such-program-on-any-path").has_value());
}

TEST(Options, EditDistanceAndNearestOption) {
  EXPECT_EQ(sph::app::edit_distance("", ""), 0u);
  EXPECT_EQ(sph::app::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(sph::app::edit_distance("--treads", "--threads"), 1u);
  EXPECT_EQ(sph::app::nearest_option("--treads"), "--threads");
  EXPECT_EQ(sph::app::nearest_option("--thread"), "--threads");
  EXPECT_EQ(sph::app::nearest_option("--no-rendr"), "--no-render");
  EXPECT_EQ(sph::app::nearest_option("--frobnicate"), "");
}

// Two locks on one folder: the second is refused naming the holder's pid (flock locks of
// two open() calls conflict even within one process); once released it is free.
TEST(OutputDir, LockIsExclusiveAndNamesTheHolder) {
  const fs::path dir = fresh_dir("lock");
  fs::create_directories(dir);
  {
    const sph::io::OutputLock held(dir);
    EXPECT_TRUE(held.held());
    EXPECT_EQ(read(dir / sph::io::kLockFileName), std::to_string(getpid()) + "\n");
    try {
      const sph::io::OutputLock second(dir);
      ADD_FAILURE() << "a second lock was granted";
    } catch (const sph::io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("pid " + std::to_string(getpid())), std::string::npos)
          << e.what();
    }
    EXPECT_THROW(sph::io::check_output_dir_free(dir), sph::io::InputError);
    EXPECT_THROW((void)sph::io::prepare_output_dir(dir, true), sph::io::InputError);
  }
  EXPECT_EQ(read(dir / sph::io::kLockFileName), "");  // released: no pid left behind
  EXPECT_NO_THROW(sph::io::check_output_dir_free(dir));
  EXPECT_NO_THROW(sph::io::OutputLock again(dir));
}

// A folder holding only a stale lock file counts as empty; anything else needs --force.
TEST(OutputDir, StaleLockFileAloneIsAnEmptyFolder) {
  const fs::path dir = fresh_dir("stale_lock");
  fs::create_directories(dir);
  std::ofstream(dir / sph::io::kLockFileName) << "999999\n";
  EXPECT_NO_THROW((void)sph::io::prepare_output_dir(dir, false));
  std::ofstream(dir / "notes.txt") << "mine\n";
  EXPECT_THROW((void)sph::io::prepare_output_dir(dir, false), sph::io::IoError);
}

TEST(OutputDir, NamesARunMayWriteOrRemove) {
  for (const char* good : {"taylor_green.mp4", "clip.mkv", "a b.mp4"}) {
    EXPECT_EQ(sph::io::output_name_problem(good), "") << good;
  }
  for (const char* bad : {"", ".", "..", "../x.mp4", "a/b.mp4", "/tmp/x.mp4", "it's.mp4", "a\"b",
                          "a\\b", "a\nb", "diagnostics.csv", "run.json", "checkpoint.bin",
                          "particles", "frames", ".sph-render.lock", "run.json.tmp"}) {
    EXPECT_NE(sph::io::output_name_problem(bad), "") << bad;
  }
  const fs::path dir = fresh_dir("remove");
  fs::create_directories(dir / "sub.mp4");
  std::ofstream(dir / "diagnostics.csv") << "keep\n";
  std::ofstream(dir / "video.mp4") << "old\n";
  EXPECT_FALSE(sph::io::remove_output_file(dir, "diagnostics.csv"));
  EXPECT_FALSE(sph::io::remove_output_file(dir, "sub.mp4"));  // a folder: left alone
  EXPECT_FALSE(sph::io::remove_output_file(dir, "../remove/video.mp4"));
  EXPECT_TRUE(fs::exists(dir / "video.mp4"));
  EXPECT_TRUE(sph::io::remove_output_file(dir, "video.mp4"));
  EXPECT_FALSE(fs::exists(dir / "video.mp4"));
  EXPECT_EQ(read(dir / "diagnostics.csv"), "keep\n");
}

// The momentum budget (METHOD.md "Energy"): only the pair forces conserve momentum.
TEST(MomentumBudget, NamesWhatExchangesMomentum) {
  sph::SimulationParams params;
  sph::ActiveTerms terms;
  EXPECT_TRUE(sph::momentum_budget(terms, params).conserved);
  EXPECT_EQ(sph::momentum_budget(terms, params).note, "");
  terms.walls = true;
  terms.gravity = true;
  EXPECT_EQ(sph::momentum_budget(terms, params).note,
            "not conserved: walls and gravity exchange momentum with the fluid; the drift is "
            "their impulse");
  terms.walls = false;
  EXPECT_EQ(sph::momentum_budget(terms, params).note,
            "not conserved: gravity exchange momentum with the fluid; the drift is their impulse");
  terms.gravity = false;
  terms.particle_shifting = true;
  params.shifting.correct_velocity = true;
  const auto shifted = sph::momentum_budget(terms, params);
  EXPECT_FALSE(shifted.conserved);
  EXPECT_NE(shifted.note.find("particle shifting's velocity correction"), std::string::npos);
  params.shifting.correct_velocity = false;
  EXPECT_TRUE(sph::momentum_budget(terms, params).conserved);
}

#ifdef SPH_HAVE_RENDER
// A frame that cannot be written (its name is taken by a folder) is reported by the time
// drain() returns, which a checkpoint calls first: no checkpoint counts a frame that failed;
// after a drain every frame submitted is on disk.
TEST(FrameOutput, DrainReportsAFailedFrame) {
  const fs::path dir = fresh_dir("drain");
  fs::create_directories(dir);
  sph::scene::Scene s = sph::scene::load_scene(
      scene("taylor_green"),
      {"particles.spacing=0.05", "output.width=64", "output.height=64", "output.fps=1000"});
  sph::Simulation sim(s.sim, sph::scene::make_particles(s));
  sph::app::FrameOutput frames(s, dir, sim.diagnostics().max_speed);
  fs::create_directories(dir / "frames" / "frame_000000.png");
  // The writer thread may fail before submit() returns (then maybe_render reports it) or
  // after; drain() waits for it, so by its end the failure has been reported either way.
  bool reported = false;
  try {
    frames.maybe_render(sim);
    frames.drain();
  } catch (const sph::io::IoError& e) {
    reported = std::string(e.what()).find("frame_000000.png") != std::string::npos;
  }
  EXPECT_TRUE(reported);
  // A good frame after a drain goes through and is counted.
  fs::remove_all(dir / "frames");
  fs::create_directories(dir / "frames");
  sph::app::FrameOutput good(s, dir, sim.diagnostics().max_speed);
  good.maybe_render(sim);
  EXPECT_NO_THROW(good.drain());
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000000.png"));
  EXPECT_EQ(good.frames(), 1);
}
#endif

}  // namespace

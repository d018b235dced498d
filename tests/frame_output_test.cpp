// How frames are made: the render thread (frames identical to the renderer called
// directly, snapshots of only the arrays a frame reads), the video's playback rate from
// the scene and the command line, and the progress lines of a batch log.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/options.hpp"
#include "app/report.hpp"
#include "scene/scene.hpp"

#ifdef SPH_HAVE_RENDER
#include "app/frame_output.hpp"
#include "render/gl_program.hpp"
#include "render/png_io.hpp"
#endif

namespace {

namespace fs = std::filesystem;

std::string scene(const std::string& name) {
  return std::string(SPH_SOURCE_DIR) + "/assets/scenes/" + name + ".toml";
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SPH_BINARY_DIR) / "frame_output_test_out" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// What a Progress writes for `updates` (elapsed seconds), on a terminal or not.
std::string progress_text(bool enabled, bool terminal, const std::vector<double>& updates) {
  std::FILE* out = std::tmpfile();
  {
    sph::app::Progress progress(enabled, 2.0, std::nullopt, out, terminal);
    long long step = 0;
    for (double elapsed : updates) {
      ++step;
      progress.update(step, 0.1 * static_cast<double>(step), elapsed, 100);
    }
    progress.done();
  }
  std::fflush(out);
  std::rewind(out);
  std::string text;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, out)) > 0)
    text.append(buffer, n);
  std::fclose(out);
  return text;
}

std::size_t count(const std::string& text, const std::string& piece) {
  std::size_t found = 0;
  for (std::size_t at = text.find(piece); at != std::string::npos; at = text.find(piece, at + 1))
    ++found;
  return found;
}

// Without a terminal: one whole line every 10 s of wall time (none before), with the step,
// t, the fraction done and the ETA; nothing when disabled (--quiet).
TEST(Progress, BatchLinesEveryTenSeconds) {
  const std::string text = progress_text(true, false, {0.0, 5.0, 9.9, 10.1, 15.0, 20.0, 20.2});
  EXPECT_EQ(count(text, "\n"), 2u) << text;
  EXPECT_EQ(count(text, "\r"), 0u) << text;
  // The 4th update (t = 0.4 of 2, 20 %, 10.1 s: ETA 40.4 s) and the 7th (35 %).
  EXPECT_NE(
      text.find("sph-render: step 4  t = 0.4000 / 2.0000   20.0%  ETA 00:40  elapsed 00:10\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("sph-render: step 7  t = 0.7000 / 2.0000   35.0%"), std::string::npos)
      << text;
  EXPECT_EQ(progress_text(false, false, {0.0, 10.0, 20.0, 30.0}), "");
}

// On a terminal the line is rewritten in place at most twice a second, ended once.
TEST(Progress, TerminalLineInPlace) {
  const std::string text = progress_text(true, true, {0.0, 0.2, 0.6, 0.7, 1.2});
  EXPECT_EQ(count(text, "\r"), 3u) << text;
  EXPECT_EQ(count(text, "\n"), 1u) << text;
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(progress_text(false, true, {0.0, 1.0}), "");
}

// output.playback: by default max(1, 3 / t_end) seconds of video per unit of simulated
// time, so every video lasts at least 3 s; a scene or --playback sets it; it must be > 0.
TEST(Playback, DefaultFollowsTEndAndCanBeSet) {
  const auto playback = [](const std::string& name, const std::vector<std::string>& set) {
    return sph::scene::load_scene(scene(name), set).output.playback;
  };
  EXPECT_DOUBLE_EQ(playback("dam_break_repulsive", {}), 10.0);  // t_end = 0.3
  EXPECT_DOUBLE_EQ(playback("taylor_green", {}), 1.5);          // t_end = 2
  EXPECT_DOUBLE_EQ(playback("taylor_green", {"time.t_end=5"}), 1.0);
  EXPECT_DOUBLE_EQ(playback("taylor_green", {"output.playback=0.25"}), 0.25);
  EXPECT_THROW(playback("taylor_green", {"output.playback=0"}), sph::scene::SceneError);
  EXPECT_THROW(playback("taylor_green", {"output.playback=-1"}), sph::scene::SceneError);
  const auto options = sph::app::parse_options({"s.toml", "-o", "d", "--playback", "4"});
  ASSERT_EQ(options.overrides.size(), 1u);
  EXPECT_EQ(options.overrides[0], "output.playback=4");
  // The resolved scene keeps it (a resumed run makes the same video).
  const auto s = sph::scene::load_scene(scene("dam_break_repulsive"), {});
  EXPECT_NE(sph::scene::to_toml(s).find("playback = 10"), std::string::npos);
}

// Every shipped scene's video lasts at least 3 s by default: it shows t_end * fps + 1
// frames or more at fps / playback a second, so at least t_end * playback seconds.
TEST(Playback, EveryShippedSceneMakesAVideoOfThreeSecondsOrMore) {
  int scenes = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(SPH_SOURCE_DIR) / "assets/scenes")) {
    if (entry.path().extension() != ".toml") continue;
    const auto s = sph::scene::load_scene(entry.path(), {});
    EXPECT_GE(s.sim.time.t_end * s.output.playback, 3.0 * (1.0 - 1e-12)) << entry.path();
    ++scenes;
  }
  EXPECT_GE(scenes, 7);
}

#ifdef SPH_HAVE_RENDER
// A snapshot holds what a frame of its quantity reads and nothing else.
TEST(FrameOutput, SnapshotHoldsOnlyTheArraysAFrameReads) {
  auto s = sph::scene::load_scene(scene("taylor_green"), {"particles.spacing=0.05"});
  const sph::Particles p = sph::scene::make_particles(s);
  sph::Particles copy;
  sph::app::copy_frame_arrays(p, sph::render::Quantity::speed, copy);
  EXPECT_EQ(copy.x, p.x);
  EXPECT_EQ(copy.y, p.y);
  EXPECT_EQ(copy.mass, p.mass);
  EXPECT_EQ(copy.density, p.density);
  EXPECT_EQ(copy.kind, p.kind);
  EXPECT_EQ(copy.vx, p.vx);
  EXPECT_EQ(copy.vy, p.vy);
  EXPECT_TRUE(copy.pressure.empty());
  EXPECT_TRUE(copy.ax.empty());
  EXPECT_TRUE(copy.density_rate.empty());
  // Reused for another quantity: the arrays it no longer needs are dropped.
  sph::app::copy_frame_arrays(p, sph::render::Quantity::pressure, copy);
  EXPECT_EQ(copy.pressure, p.pressure);
  // The automatic range reads the flow's divergence, so every snapshot has the velocities.
  EXPECT_EQ(copy.vx, p.vx);
  sph::app::copy_frame_arrays(p, sph::render::Quantity::vorticity, copy);
  EXPECT_EQ(copy.vy, p.vy);
  EXPECT_TRUE(copy.pressure.empty());
  sph::app::copy_frame_arrays(p, sph::render::Quantity::id, copy);
  EXPECT_EQ(copy.id, p.id);
  sph::app::copy_frame_arrays(p, sph::render::Quantity::dye, copy);
  EXPECT_EQ(copy.dye, p.dye);
  EXPECT_TRUE(copy.id.empty());
}

// Every colouring and the arrow overlay render through the render thread (a snapshot that
// lacks an array the frame reads fails the run with exit 4).
TEST(FrameOutput, EveryQuantityRendersFromItsSnapshot) {
  for (const char* color : {"density", "speed", "pressure", "vorticity", "dye", "id"}) {
    // No scene range: the automatic one, which reads more than the quantity itself.
    const fs::path dir = fresh_dir(std::string("quantity_") + color);
    auto s = sph::scene::load_scene(
        scene("taylor_green"), {"particles.spacing=0.05", "output.width=96", "output.height=96",
                                std::string("output.color=") + color, "output.arrows=true",
                                "output.dye=x > 0.5", "output.color_range=auto"});
    sph::Simulation sim(s.sim, sph::scene::make_particles(s));
    sph::app::FrameOutput frames(s, dir, sim.diagnostics().max_speed);
    frames.maybe_render(sim);
    EXPECT_NO_THROW(frames.finish()) << color;
    EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000000.png")) << color;
  }
}

// Frames drawn on the render thread while the simulation steps on are byte for byte the
// frames of the renderer called on each state directly: each frame is its own snapshot
// (the queue is full most of the time, so the simulation waits on it).
TEST(FrameOutput, ThreadedFramesEqualDirectRenders) {
  const fs::path dir = fresh_dir("threaded");
  auto s = sph::scene::load_scene(
      scene("taylor_green"),
      {"particles.spacing=0.05", "output.width=96", "output.height=96", "output.fps=1000"});
  sph::Simulation sim(s.sim, sph::scene::make_particles(s));
  sph::Simulation twin(s.sim, sph::scene::make_particles(s));
  const double speed = sim.diagnostics().max_speed;
  sph::app::FrameOutput frames(s, dir, speed);
  sph::render::Renderer direct(sph::app::frame_settings(s, speed));
  std::vector<sph::render::Image> expected;
  const auto direct_frame = [&] {
    sph::render::FrameInput input;
    input.particles = &twin.particles();
    input.width = s.sim.domain.width;
    input.height = s.sim.domain.height;
    input.smoothing_length = twin.params().smoothing_length;
    input.time = twin.time();
    input.periodic_x = twin.params().domain.periodic_x;
    input.periodic_y = twin.params().domain.periodic_y;
    expected.push_back(direct.render(input));
  };
  frames.maybe_render(sim);
  direct_frame();
  for (int step = 0; step < 8; ++step) {
    ASSERT_EQ(sim.step(), sph::StepStatus::ok);
    ASSERT_EQ(twin.step(), sph::StepStatus::ok);
    frames.final_frame(sim);  // one frame per state
    direct_frame();
  }
  frames.finish();
  ASSERT_EQ(frames.frames(), static_cast<std::int64_t>(expected.size()));
  for (std::size_t k = 0; k < expected.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06zu.png", k);
    const sph::render::Image got = sph::render::read_png(dir / "frames" / name);
    EXPECT_TRUE(got.rgb == expected[k].rgb) << name << " differs from the direct render";
  }
  // The colour range the first frame chose is the checkpoint's.
  sph::io::OutputProgress progress;
  frames.save(progress);
  EXPECT_TRUE(progress.has_color_range);
  EXPECT_EQ(progress.frames, 9);
}

// The context is the one the build chose (SPH_GL), and it draws on llvmpipe.
TEST(FrameOutput, ContextIsTheConfiguredBackend) {
  EXPECT_STREQ(sph::render::detail::gl_backend(), SPH_EXPECTED_GL);
  sph::render::RenderSettings settings;
  settings.width = settings.height = 64;
  const sph::render::Renderer renderer(settings);
  EXPECT_NE(renderer.gl_renderer().find("llvmpipe"), std::string::npos) << renderer.gl_renderer();
}

// The renderer is created on the render thread; if it cannot be, the constructor says why
// (a shader folder without the shaders).
TEST(FrameOutput, RendererFailureReachesTheCaller) {
  const fs::path dir = fresh_dir("no_shaders");
  const auto s =
      sph::scene::load_scene(scene("taylor_green"), {"output.width=64", "output.height=64"});
  const char* old = std::getenv("SPH_SHADER_DIR");
  const std::string kept = old ? old : "";
  setenv("SPH_SHADER_DIR", dir.c_str(), 1);
  EXPECT_THROW(sph::app::FrameOutput(s, dir, 1.0), std::runtime_error);
  if (old) {
    setenv("SPH_SHADER_DIR", kept.c_str(), 1);
  } else {
    unsetenv("SPH_SHADER_DIR");
  }
}
#endif

}  // namespace

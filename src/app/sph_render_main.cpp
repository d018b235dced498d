// sph-render: advance a scene, write diagnostics.csv, run.json, particle dumps and (with
// the renderer) PNG frames and a video. Thin: the work is in sph_core, sph_scene, sph_io
// and sph_render.
//
// Exit codes: 0 completed, 2 bad input (arguments, scene, or a checkpoint that cannot be
// resumed), 3 diverged, 4 output could not be written, 130 / 143 interrupted by SIGINT /
// SIGTERM (after writing a checkpoint that --resume continues).

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "app/locate.hpp"
#include "app/resources.hpp"
#include "io/checkpoint.hpp"
#include "io/diagnostics_csv.hpp"
#include "io/io_error.hpp"
#include "io/output_dir.hpp"
#include "io/particle_dump.hpp"
#include "io/run_summary.hpp"
#include "io/vtk.hpp"
#include "scene/scene.hpp"
#include "sph/eos.hpp"
#include "sph/pair_sweeps.hpp"
#include "sph/simulation.hpp"

#ifdef SPH_HAVE_RENDER
#include "render/frame_schedule.hpp"
#include "render/frame_writer.hpp"
#include "render/renderer.hpp"
#endif

namespace fs = std::filesystem;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitOutput = 4;

const char* kUsage = R"(usage: sph-render SCENE.toml --out DIR [options]
       sph-render --resume DIR [--steps N] [--t-end T] [--threads N] [--checkpoint-every T]
                               [--no-plot] [--quiet]

Advances an SPH scene and writes, in DIR:
  diagnostics.csv         energy, momentum and density, one row per output step
  run.json                run summary (status, timings, drifts, the resolved scene)
  particles/              particle dumps (first and final state, and every --dump-every)
  frames/frame_NNNNNN.png frames at output.fps per unit of simulated time (unless --no-render)
  diagnostics.png         chart of the energy terms and the drifts (scripts/plot-diagnostics)
  NAME.mp4                with --video (scripts/make-video.sh, needs ffmpeg)
  checkpoint.bin          with --checkpoint-every, and when interrupted: the state to resume
  vtk/, particles.pvd     with --vtk-every: VTK PolyData for ParaView (docs/PARAVIEW.md)

options:
  --out DIR          output folder (required); it must not exist or be empty
  --force            reuse a non-empty DIR, replacing the files a run writes there
  --set KEY=VALUE    override a scene key, e.g. --set time.integrator=euler
                     --set fluid.viscosity.alpha=0.5 (repeatable; see docs/SCENES.md)
  --steps N          stop after N steps (also stops at time.t_end)
  --t-end T          simulated time to reach (same as --set time.t_end=T)
  --threads N        OpenMP threads (default: all cores, at most one per 1024 particles);
                     results are bit-identical for any N
  --dump-every K     particle dump every K steps (same as --set output.dump_every=K)
  --no-render        write no frames (the CSV, dumps and run.json only)
  --color Q          colour frames by density | speed | pressure (output.color)
  --mode M           field | particles (output.mode)
  --video            encode the frames to DIR/NAME.mp4 at the end (output.video)
  --no-plot          do not write diagnostics.png
  --quiet            no progress line and no summary
  --checkpoint-every T  write DIR/checkpoint.bin every T of simulated time (atomically)
  --resume DIR       continue the run in DIR from DIR/checkpoint.bin: the CSV, dumps and
                     frames go on where it left off and the result is bit-identical to a run
                     never interrupted; only the options in the second usage line apply
  --vtk-every K      write DIR/vtk/particles_NNNNNN.vtp every K steps (and the first and
                     final state), listed with their times in DIR/particles.pvd
  --help             this text
  --version          version

exit codes: 0 completed, 2 bad input (or a checkpoint that cannot be resumed), 3 diverged,
            4 output not writable (or disk full), 130 interrupted (SIGINT), 143 terminated
            (SIGTERM); interrupted runs write DIR/checkpoint.bin first
)";

struct Options {
  fs::path scene_file;
  fs::path out;
  bool force = false;
  std::vector<std::string> overrides;
  std::optional<long long> steps;
  std::optional<int> threads;
  bool render = true;
  bool plot = true;
  bool quiet = false;
  bool resume = false;                     ///< --resume: continue the run in `out`
  std::optional<double> checkpoint_every;  ///< simulated time between checkpoints
  std::optional<long long> vtk_every;      ///< steps between .vtp files
  std::vector<std::string> fixed;          ///< options a resumed run cannot take
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

long long parse_integer(const std::string& option, const std::string& text, long long min) {
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value < min) {
    throw UsageError(option + ": expected an integer >= " + std::to_string(min) + ", got '" + text +
                     "'");
  }
  return value;
}

double parse_positive(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !(value > 0.0) || !std::isfinite(value)) {
    throw UsageError(option + ": expected a positive number, got '" + text + "'");
  }
  return value;
}

Options parse_options(int argc, char** argv) {
  Options o;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= args.size()) throw UsageError(a + ": missing value");
      return args[++k];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(kExitOk);
    } else if (a == "--version") {
      std::printf("sph-render %s\n", SPH_VERSION);
      std::exit(kExitOk);
    } else if (a == "--out" || a == "-o") {
      o.out = value();
      o.fixed.push_back(a);
    } else if (a == "--resume") {
      o.out = value();
      o.resume = true;
    } else if (a == "--checkpoint-every") {
      o.checkpoint_every = parse_positive(a, value());
    } else if (a == "--vtk-every") {
      o.vtk_every = parse_integer(a, value(), 1);
      o.fixed.push_back(a);
    } else if (a == "--force") {
      o.force = true;
      o.fixed.push_back(a);
    } else if (a == "--set") {
      o.overrides.push_back(value());
      o.fixed.push_back(a);
    } else if (a == "--steps") {
      o.steps = parse_integer(a, value(), 0);
    } else if (a == "--t-end") {
      o.overrides.push_back("time.t_end=" + value());
    } else if (a == "--threads") {
      o.threads = static_cast<int>(parse_integer(a, value(), 1));
    } else if (a == "--dump-every") {
      o.overrides.push_back("output.dump_every=" + value());
      o.fixed.push_back(a);
    } else if (a == "--no-render") {
      o.render = false;
      o.fixed.push_back(a);
    } else if (a == "--color") {
      o.overrides.push_back("output.color=" + value());
      o.fixed.push_back(a);
    } else if (a == "--mode") {
      o.overrides.push_back("output.mode=" + value());
      o.fixed.push_back(a);
    } else if (a == "--video") {
      o.overrides.push_back("output.video=true");
      o.fixed.push_back(a);
    } else if (a == "--no-plot") {
      o.plot = false;
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "' (see --help)");
    } else if (o.scene_file.empty()) {
      o.scene_file = a;
    } else {
      throw UsageError("more than one scene file: '" + o.scene_file.string() + "' and '" + a + "'");
    }
  }
  if (o.resume) {
    // The run goes on as it was: its scene and settings are the checkpoint's.
    if (!o.scene_file.empty()) o.fixed.push_back("a scene file");
    if (!o.fixed.empty()) {
      throw UsageError("--resume continues the run as it was set up: " + o.fixed.front() +
                       " cannot be given with it (see --help)");
    }
    return o;
  }
  if (o.scene_file.empty()) throw UsageError("no scene file given (see --help)");
  if (o.out.empty()) throw UsageError("--out DIR is required (see --help)");
  return o;
}

std::atomic<int> g_signal{0};

extern "C" void on_signal(int signal_number) {
  if (g_signal.exchange(signal_number) != 0) {
    // Second signal: leave at once. Finished files were written atomically or flushed row
    // by row, so nothing already complete is corrupted.
    _exit(128 + signal_number);
  }
}

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

double momentum_scale(const sph::Particles& p) {
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s += p.mass[i] * std::hypot(p.vx[i], p.vy[i]);
  return s;
}

/// Sum of the fluid particles' masses [mass]: the M of the momentum sum in diagnostics.csv,
/// which counts fluid particles only (scripts/plot-diagnostics draws |P - P0| / (M max|v|)).
double fluid_mass(const sph::Particles& p) {
  double m = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == sph::ParticleKind::fluid) m += p.mass[i];
  }
  return m;
}

/// Runs a helper script; returns its exit status (127 when it cannot be started).
int run_script(const fs::path& script, const std::vector<std::string>& args, bool quiet) {
  std::string command = "'" + script.string() + "'";
  for (const auto& a : args)
    command += " '" + a + "'";
  if (quiet) command += " > /dev/null";
  const int status = std::system(command.c_str());
  if (status == -1) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

class Progress {
 public:
  Progress(bool enabled, double t_end, std::optional<long long> max_steps)
      : enabled_(enabled && isatty(STDERR_FILENO)), t_end_(t_end), max_steps_(max_steps) {}

  void update(const sph::Simulation& sim, double elapsed, std::size_t particles) {
    if (!enabled_ || elapsed - last_ < 0.5) return;
    last_ = elapsed;
    double fraction = sim.time() / t_end_;
    if (max_steps_ && *max_steps_ > 0) {
      fraction = std::max(fraction, static_cast<double>(sim.step_count()) / *max_steps_);
    }
    const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr,
                 "\rstep %lld  t = %.4f / %.4f  %5.1f%%  ETA %02d:%02d  %.2f M particle-steps/s ",
                 static_cast<long long>(sim.step_count()), sim.time(), t_end_, 100.0 * fraction,
                 static_cast<int>(eta) / 60, static_cast<int>(eta) % 60,
                 static_cast<double>(particles) * sim.step_count() / std::max(elapsed, 1e-9) / 1e6);
    dirty_ = true;
  }
  void done() {
    if (dirty_) std::fprintf(stderr, "\n");
    dirty_ = false;
  }

 private:
  bool enabled_;
  double t_end_;
  std::optional<long long> max_steps_;
  double last_ = -1.0;
  bool dirty_ = false;
};

#ifdef SPH_HAVE_RENDER
/// Frames at output.fps per unit simulated time, encoded by a writer thread.
/// The default colour range of density and pressure, fixed for the run. A uniform initial
/// density would give the first frame a degenerate range, so it comes from physics: in a
/// weakly compressible flow |rho - rho0| / rho0 is at most of the order of the Mach number
/// Ma = max|v| / c_s (c_s^2 = dp/drho at rho0; linear acoustics), so the range is
/// rho0 (1 -+ Ma), at least -+0.1 %, and for pressure the EOS's image of it.
std::pair<double, double> physical_range(const sph::scene::Scene& scene, double max_speed) {
  const sph::EquationOfStateModel eos(scene.sim.fluid);
  const double rho0 = scene.sim.fluid.rest_density;
  const double mach = max_speed / std::sqrt(eos.sound_speed_squared(rho0));
  const double half_width = std::max(mach, 1e-3);
  const double low = rho0 * (1.0 - half_width), high = rho0 * (1.0 + half_width);
  if (scene.output.color == "pressure") return {eos.pressure(low), eos.pressure(high)};
  return {low, high};
}

class FrameOutput {
 public:
  FrameOutput(const sph::scene::Scene& scene, const fs::path& dir, double initial_max_speed)
      : dir_(dir / "frames") {
    sph::render::RenderSettings settings;
    settings.width = scene.output.width;
    settings.height = scene.output.height;
    const auto mode = sph::render::parse_mode(scene.output.mode);
    const auto quantity = sph::render::parse_quantity(scene.output.color);
    if (!mode || !quantity) throw std::invalid_argument("unknown output.mode or output.color");
    settings.mode = *mode;
    settings.quantity = *quantity;
    settings.colormap = scene.output.colormap == "auto" ? "" : scene.output.colormap;
    settings.has_range = scene.output.has_color_range;
    settings.range_min = scene.output.color_min;
    settings.range_max = scene.output.color_max;
    if (!settings.has_range && scene.output.color != "speed") {
      std::tie(settings.range_min, settings.range_max) = physical_range(scene, initial_max_speed);
      settings.has_range = true;
    }
    settings.rest_density = scene.sim.fluid.rest_density;
    settings.label = scene.output.color;
    renderer_ = std::make_unique<sph::render::Renderer>(settings);
    schedule_ = std::make_unique<sph::render::FrameSchedule>(scene.output.fps);
    fs::create_directories(dir_);
  }

  /// Renders the frames due at the simulation's time (at most one per call).
  void maybe_render(const sph::Simulation& sim) {
    if (!schedule_->due(sim.time())) return;
    while (schedule_->due(sim.time()))
      schedule_->advance();  // a long step skips frames
    render(sim, schedule_->next_index() - 1);
  }

  /// The final state always gets a frame, unless one was just taken at this time.
  void final_frame(const sph::Simulation& sim) {
    if (last_time_ == sim.time()) return;
    render(sim, schedule_->next_index());
    schedule_->advance();
  }

  void finish() {
    writer_.finish();
    if (!writer_.error().empty()) throw sph::io::IoError(dir_, writer_.error());
  }
  std::int64_t frames() const { return frames_; }

  /// Where the frames had got, for a checkpoint; restore() continues from there.
  void save(sph::io::OutputProgress& progress) const {
    progress.frames = frames_;
    progress.frame_schedule = schedule_->next_index();
    progress.last_frame_time = last_time_;
    const auto range = renderer_->range();
    progress.has_color_range = range.has_value();
    if (range) std::tie(progress.color_min, progress.color_max) = *range;
  }
  void restore(const sph::io::OutputProgress& progress) {
    frames_ = progress.frames;
    while (schedule_->next_index() < progress.frame_schedule)
      schedule_->advance();
    last_time_ = progress.last_frame_time;
    if (progress.has_color_range && !renderer_->settings().has_range) {
      // The range the first frame chose, not one from the state resumed at.
      sph::render::RenderSettings settings = renderer_->settings();
      settings.has_range = true;
      settings.range_min = progress.color_min;
      settings.range_max = progress.color_max;
      renderer_ = std::make_unique<sph::render::Renderer>(settings);
    }
  }

 private:
  void render(const sph::Simulation& sim, int) {
    const auto& p = sim.params();
    sph::render::FrameInput input;
    input.particles = &sim.particles();
    input.width = p.domain.width;
    input.height = p.domain.height;
    input.smoothing_length = p.smoothing_length;
    input.time = sim.time();
    input.periodic_x = p.domain.periodic_x;
    input.periodic_y = p.domain.periodic_y;
    char name[64];
    std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(frames_));
    writer_.submit(renderer_->render(input), dir_ / name);
    if (!writer_.error().empty()) throw sph::io::IoError(dir_, writer_.error());
    ++frames_;
    last_time_ = sim.time();
  }

  fs::path dir_;
  std::unique_ptr<sph::render::Renderer> renderer_;
  std::unique_ptr<sph::render::FrameSchedule> schedule_;
  sph::render::FrameWriter writer_;
  std::int64_t frames_ = 0;
  double last_time_ = -1.0;
};
#endif

/// Refuses, before anything is allocated, a scene whose lattice needs more memory to lay
/// than the machine has (the count is the lattice's sites, an upper bound on the fill's
/// particles); returns the inputs for the check of the whole run, once they are laid.
sph::app::MemoryInputs check_memory(const sph::scene::Scene& scene,
                                    const sph::LatticeLayout& layout, const Options& options) {
  sph::app::MemoryInputs inputs = sph::app::memory_inputs(scene, layout);
  inputs.render = options.render;
  inputs.vtk = options.vtk_every.has_value();
  inputs.checkpoint = options.checkpoint_every.has_value();
  const std::string refusal = sph::app::setup_memory_refusal(inputs, sph::app::available_memory());
  if (!refusal.empty()) throw UsageError(scene.source.string() + ": " + refusal);
  return inputs;
}

/// Refuses, before the run allocates its arrays, frames and files, a run whose laid
/// particles need more memory than the machine has.
void check_memory(const sph::scene::Scene& scene, sph::app::MemoryInputs inputs,
                  const sph::Particles& particles) {
  sph::app::count_particles(inputs, particles);
  const std::string refusal = sph::app::memory_refusal(inputs, sph::app::available_memory());
  if (!refusal.empty()) throw UsageError(scene.source.string() + ": " + refusal);
}

/// The scene of a resumed run: the checkpoint's resolved scene (with --t-end, if given), and
/// the smoothing length and re-sort interval it ran with.
sph::scene::Scene resumed_scene(const sph::io::Checkpoint& checkpoint, const Options& options) {
  sph::scene::Scene scene = sph::scene::parse_scene(
      checkpoint.scene_toml, options.out / "checkpoint.bin", options.overrides);
  scene.name = checkpoint.scene_name;
  scene.source = checkpoint.scene_file;
  scene.sim.smoothing_length = checkpoint.smoothing_length;
  return scene;
}

int run(const Options& options) {
  // 0. A resumed run starts from its checkpoint, read whole and checked before the run's
  //    folder is touched.
  std::optional<sph::io::Checkpoint> checkpoint;
  if (options.resume) checkpoint = sph::io::read_checkpoint(options.out / "checkpoint.bin");

  // 1. The scene: every input error is reported before anything is written.
  sph::app::MemoryInputs memory;
  const auto memory_check = [&](const auto& s, const auto& layout) {
    memory = check_memory(s, layout, options);
  };
  sph::scene::Scene scene =
      checkpoint ? resumed_scene(*checkpoint, options)
                 : sph::scene::load_scene(options.scene_file, options.overrides, memory_check);
  if (options.threads) scene.sim.threads = *options.threads;
  std::unique_ptr<sph::Simulation> simulation;
  try {
    if (checkpoint) {
      simulation = std::make_unique<sph::Simulation>(scene.sim, std::move(checkpoint->state));
    } else {
      sph::Particles particles = sph::scene::make_particles(scene);
      check_memory(scene, memory, particles);
      simulation = std::make_unique<sph::Simulation>(scene.sim, std::move(particles));
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError((checkpoint ? options.out / "checkpoint.bin" : options.scene_file).string() +
                     ": " + e.what());
  }
  sph::Simulation& sim = *simulation;
  const std::size_t particle_count = sim.particles().size();

  // What the command line set, or for a resumed run what its checkpoint kept.
  sph::io::RunSettings settings;
  settings.render = checkpoint ? checkpoint->settings.render : options.render;
  settings.max_steps = options.steps ? *options.steps
                       : checkpoint  ? checkpoint->settings.max_steps
                                     : -1;
  settings.checkpoint_every = options.checkpoint_every ? *options.checkpoint_every
                              : checkpoint             ? checkpoint->settings.checkpoint_every
                                                       : 0.0;
  settings.vtk_every = options.vtk_every ? *options.vtk_every
                       : checkpoint      ? checkpoint->settings.vtk_every
                                         : 0;
  const std::optional<long long> max_steps =
      settings.max_steps >= 0 ? std::optional<long long>(settings.max_steps) : std::nullopt;

  bool render = settings.render;
#ifndef SPH_HAVE_RENDER
  if (render && !options.quiet) {
    std::fprintf(stderr,
                 "sph-render: built without the renderer (SPH_BUILD_RENDER=OFF): "
                 "no frames are written\n");
  }
  render = false;
#endif
  if (!render && scene.output.video) {
    throw UsageError("output.video needs frames: drop --no-render (or output.video)");
  }

  // 2. The output folder: a fresh one, or the resumed run's, cut back to the checkpoint
  //    (the CSV is checked against it first, so a mismatch changes nothing).
  std::optional<sph::io::DiagnosticsCsv> csv_file;
  if (checkpoint) {
    csv_file.emplace(options.out / "diagnostics.csv", checkpoint->outputs.csv_rows,
                     checkpoint->outputs.last_csv_step);
    sph::io::discard_outputs_after(options.out, sim.step_count(), checkpoint->outputs,
                                   scene.output.dump_every);
    std::error_code ignored;
    fs::remove(options.out / scene.output.video_name, ignored);
  } else {
    sph::io::prepare_output_dir(options.out, options.force);
    csv_file.emplace(options.out / "diagnostics.csv");
  }
  sph::io::DiagnosticsCsv& csv = *csv_file;
  sph::io::RunSummary summary;
  summary.scene_name = scene.name;
  summary.scene_file = checkpoint ? checkpoint->scene_file
                                  : fs::absolute(options.scene_file).lexically_normal().string();
  summary.scene_toml = sph::scene::to_toml(scene);
  summary.particles = static_cast<std::int64_t>(particle_count);
  summary.total_mass = fluid_mass(sim.particles());
  summary.t_end = scene.sim.time.t_end;
  summary.threads = sim.threads();
  summary.pair_sweeps = sph::sweeps::name(sph::sweeps::best_isa());
  summary.terms = sim.active_terms();
  if (summary.terms.walls || summary.terms.gravity) {
    // METHOD.md "Energy": only the antisymmetric pair forces conserve momentum.
    summary.momentum_conserved = false;
    summary.momentum_note = std::string("not conserved: ") +
                            (summary.terms.walls && summary.terms.gravity ? "walls and gravity"
                             : summary.terms.walls                        ? "walls"
                                                                          : "gravity") +
                            " exchange momentum with the fluid; the drift is their impulse";
  } else if (summary.terms.particle_shifting && scene.sim.shifting.correct_velocity) {
    // The Taylor correction (shifting.hpp) changes each velocity on its own, not in pairs.
    summary.momentum_conserved = false;
    summary.momentum_note =
        "not conserved: particle shifting's velocity correction (dr . grad) v is not "
        "antisymmetric in pairs; the drift is its truncation error";
  }
  summary.fps = render ? scene.output.fps : 0.0;
  const fs::path summary_path = options.out / "run.json";
  sph::io::write_run_summary(summary_path, summary);

  // The step-0 row: drifts are relative to it (and the frames' colour range derives from it).
  const sph::Diagnostics initial = checkpoint ? checkpoint->initial : sim.diagnostics();
  const double momentum_norm =
      checkpoint ? checkpoint->momentum_scale : std::max(momentum_scale(sim.particles()), 1e-300);
#ifdef SPH_HAVE_RENDER
  std::unique_ptr<FrameOutput> frames;
  if (render) {
    frames = std::make_unique<FrameOutput>(scene, options.out, initial.max_speed);
    if (checkpoint) frames->restore(checkpoint->outputs);
  }
#endif
  std::optional<sph::io::VtkSeries> vtk;
  if (settings.vtk_every > 0) {
    vtk.emplace(options.out,
                checkpoint ? checkpoint->outputs.vtk : std::vector<sph::io::VtkStep>{});
  }

  sph::Diagnostics last_row = initial;
  if (checkpoint) {
    // The last row the checkpointed run wrote; its values matter only if it is this state's.
    if (checkpoint->outputs.last_csv_step == sim.step_count()) last_row = sim.diagnostics();
    last_row.step = checkpoint->outputs.last_csv_step;
    if (vtk) vtk->write_collection();
  } else {
    csv.write(initial);
    sph::io::write_particle_dump(sph::io::particle_dump_path(options.out, 0), sim.particles());
    if (vtk) vtk->write(sim.particles(), 0, sim.time());
#ifdef SPH_HAVE_RENDER
    if (frames) frames->maybe_render(sim);
#endif
  }
  const double previous_wall = checkpoint ? checkpoint->wall_seconds : 0.0;
  if (checkpoint && !options.quiet) {
    std::printf("%s: resuming at step %lld, t = %.6g\n", scene.name.c_str(),
                static_cast<long long>(sim.step_count()), sim.time());
  }

  // Everything --resume needs to go on from this state, as the outputs stand now.
  auto save_checkpoint = [&](double wall_seconds) {
    sph::io::Checkpoint c;
    c.scene_toml = summary.scene_toml;
    c.scene_name = scene.name;
    c.scene_file = summary.scene_file;
    c.smoothing_length = scene.sim.smoothing_length;
    c.state = sim.state();
    c.initial = initial;
    c.momentum_scale = momentum_norm;
    c.wall_seconds = wall_seconds;
    c.settings = settings;
    c.outputs.csv_rows = csv.rows();
    c.outputs.last_csv_step = last_row.step;
#ifdef SPH_HAVE_RENDER
    if (frames) frames->save(c.outputs);
#endif
    if (vtk) c.outputs.vtk = vtk->steps();
    sph::io::write_checkpoint(options.out / "checkpoint.bin", c);
  };
  // Checkpoints at multiples of --checkpoint-every in simulated time.
  const double checkpoint_every = settings.checkpoint_every;
  const auto next_checkpoint_after = [&](double t) {
    return (std::floor(t / checkpoint_every * (1.0 + 1e-12)) + 1.0) * checkpoint_every;
  };
  double next_checkpoint = checkpoint_every > 0 ? next_checkpoint_after(sim.time()) : 0.0;

  install_signal_handlers();
  Progress progress(!options.quiet, scene.sim.time.t_end, max_steps);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const double t_end = scene.sim.time.t_end;
  const int csv_every = scene.output.csv_every;
  const int dump_every = scene.output.dump_every;
  bool diverged = false;

  auto finished = [&] {
    if (max_steps && sim.step_count() >= *max_steps) return true;
    return sim.time() >= t_end * (1.0 - 1e-12);
  };
  while (!finished() && g_signal.load() == 0) {
    if (sim.step() != sph::StepStatus::ok) {
      diverged = true;
      break;
    }
    const std::int64_t step = sim.step_count();
    const bool last = finished();
    if (step % csv_every == 0 || last) {
      last_row = sim.diagnostics();
      csv.write(last_row);
    }
    if (dump_every > 0 && step % dump_every == 0 && !last) {
      sph::io::write_particle_dump(sph::io::particle_dump_path(options.out, step), sim.particles());
    }
    if (vtk && step % settings.vtk_every == 0 && !last) {
      vtk->write(sim.particles(), step, sim.time());
    }
#ifdef SPH_HAVE_RENDER
    if (frames) frames->maybe_render(sim);
#endif
    if (checkpoint_every > 0 && !last && sim.time() >= next_checkpoint * (1.0 - 1e-12)) {
      save_checkpoint(previous_wall + elapsed());
      next_checkpoint = next_checkpoint_after(sim.time());
    }
    progress.update(sim, previous_wall + elapsed(), particle_count);
  }
  const double wall = previous_wall + elapsed();
  progress.done();
  // Interrupted: the state to resume from, taken before the final row, dump and frame below
  // (which a resumed run drops again, as the uninterrupted run has none of them).
  if (!diverged && g_signal.load() != 0) save_checkpoint(wall);

  // 3. How it ended.
  int exit_code = kExitOk;
  if (diverged) {
    summary.status = "diverged";
    summary.message = sim.divergence_reason();
    exit_code = kExitDiverged;
    std::fprintf(stderr, "sph-render: diverged at %s\n", sim.divergence_reason().c_str());
  } else {
    if (last_row.step != sim.step_count()) {
      last_row = sim.diagnostics();
      csv.write(last_row);
    }
    sph::io::write_particle_dump(sph::io::particle_dump_path(options.out, sim.step_count()),
                                 sim.particles());
    if (vtk) vtk->write(sim.particles(), sim.step_count(), sim.time());
#ifdef SPH_HAVE_RENDER
    if (frames) frames->final_frame(sim);
#endif
    if (g_signal.load() != 0) {
      summary.status = "interrupted";
      summary.message = g_signal.load() == SIGINT ? "SIGINT" : "SIGTERM";
      exit_code = 128 + g_signal.load();
    } else {
      summary.status = "completed";
    }
  }
#ifdef SPH_HAVE_RENDER
  if (frames) {
    frames->finish();
    summary.frames = frames->frames();
  }
#endif
  summary.steps = sim.step_count();
  summary.time = sim.time();
  summary.last_dt = sim.last_dt();
  summary.wall_seconds = wall;
  summary.particle_steps_per_second =
      wall > 0 ? static_cast<double>(particle_count) * static_cast<double>(sim.step_count()) / wall
               : 0.0;
  summary.force_evaluations = sim.force_evaluations();
  summary.steps_with_force_violations = sim.steps_with_violations();
  summary.relative_energy_drift = (last_row.total_energy - initial.total_energy) /
                                  std::max(std::abs(initial.total_energy), 1e-300);
  // Where walls or gravity act the fluid may start at rest: then the scale is the larger
  // of the initial and the final sum m |v|.
  const double momentum_denominator =
      summary.momentum_conserved ? momentum_norm
                                 : std::max(momentum_norm, momentum_scale(sim.particles()));
  summary.relative_momentum_drift = std::hypot(last_row.momentum_x - initial.momentum_x,
                                               last_row.momentum_y - initial.momentum_y) /
                                    momentum_denominator;
  summary.peak_resident_bytes = sph::app::peak_resident_bytes();
  sph::io::write_run_summary(summary_path, summary);

  if (!options.quiet) {
    std::printf(
        "%s: %s, %lld particles, %lld steps to t = %.6g in %.2f s "
        "(%.3g particle-steps/s, %d threads; peak memory %.0f MB, %.0f bytes/particle)\n",
        scene.name.c_str(), summary.status.c_str(), static_cast<long long>(particle_count),
        static_cast<long long>(summary.steps), summary.time, wall,
        summary.particle_steps_per_second, summary.threads,
        static_cast<double>(summary.peak_resident_bytes) / 1e6,
        particle_count > 0
            ? static_cast<double>(summary.peak_resident_bytes) / static_cast<double>(particle_count)
            : 0.0);
    std::printf(
        "  energy drift %.3e (relative), momentum drift %.3e, dissipated %.3e; "
        "force-bound violations in %lld of %lld steps\n",
        summary.relative_energy_drift, summary.relative_momentum_drift, last_row.dissipated_energy,
        static_cast<long long>(summary.steps_with_force_violations),
        static_cast<long long>(summary.steps));
    if (!summary.momentum_conserved) std::printf("  momentum %s\n", summary.momentum_note.c_str());
    if (summary.steps > 0 && 2 * summary.steps_with_force_violations > summary.steps) {
      std::printf(
          "  warning: most steps broke the force bound (S-25); lower time.cfl or set "
          "time.adaptive = true\n");
    }
  }

  // 4. Charts and video; their failure is reported but keeps the run's status.
  if (options.plot) {
    if (const auto script = sph::app::find_script("plot-diagnostics")) {
      if (run_script(*script, {options.out.string()}, options.quiet) != 0) {
        std::fprintf(stderr,
                     "sph-render: warning: scripts/plot-diagnostics failed; "
                     "diagnostics.png not written\n");
      }
    } else {
      std::fprintf(stderr, "sph-render: warning: scripts/plot-diagnostics not found\n");
    }
  }
#ifdef SPH_HAVE_RENDER
  if (render && scene.output.video && exit_code == kExitOk) {
    const auto script = sph::app::find_script("make-video.sh");
    if (!script) throw sph::io::IoError(options.out, "scripts/make-video.sh not found");
    const int status = run_script(
        *script, {options.out.string(), (options.out / scene.output.video_name).string()},
        options.quiet);
    if (status != 0) {
      std::fprintf(stderr, "sph-render: video encoding failed (make-video.sh exit %d)\n", status);
      if (exit_code == kExitOk) exit_code = kExitOutput;
    }
  }
#endif
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_options(argc, argv));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "sph-render: %s\n", e.what());
    return kExitBadInput;
  } catch (const sph::scene::SceneError& e) {
    std::fprintf(stderr, "sph-render: %s\n", e.what());
    return kExitBadInput;
  } catch (const sph::io::InputError& e) {
    std::fprintf(stderr, "sph-render: %s\n", e.what());
    return kExitBadInput;
  } catch (const sph::io::IoError& e) {
    std::fprintf(stderr, "sph-render: %s\n", e.what());
    return kExitOutput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sph-render: error: %s\n", e.what());
    return kExitOutput;
  }
}

#include "app/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "app/helpers.hpp"
#include "app/locate.hpp"
#include "app/report.hpp"
#include "app/resources.hpp"
#include "app/thread_governor.hpp"
#include "io/io_error.hpp"
#include "io/output_dir.hpp"
#include "io/particle_dump.hpp"
#include "io/run_folder.hpp"
#include "sph/conservation.hpp"
#include "sph/eos.hpp"
#include "sph/pair_sweeps.hpp"

#ifdef SPH_HAVE_RENDER
#include "app/frame_output.hpp"
#else
namespace sph::app {
class FrameOutput {};  // built without the renderer: no frames
}  // namespace sph::app
#endif

namespace fs = std::filesystem;

namespace sph::app {

namespace {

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

/// The video frame rates FFmpeg 5.1 (Debian 12) encodes to H.264 in MP4 as make-video.sh
/// calls it [frames per second of video]. Measured with `ffmpeg -framerate R -i
/// frame_%06d.png -c:v libx264 -pix_fmt yuv420p ... out.mp4` on 3 and 300 64x64 frames:
/// R <= 2e-5 fails ("Application provided duration ... is invalid" or "Not yet implemented":
/// a frame's duration overflows the muxer's 32 bits), 3e-5 works; above about 1.001e6 the
/// MP4 keeps 1001000/1 whatever R is (1e8 and 2^31 - 1 encode at that rate, a wrong video),
/// and from 2^32 - 1 (or 1e10) the rate does not parse. Kept inside, with a margin below.
constexpr double kMinVideoRate = 1e-4;
constexpr double kMaxVideoRate = 1e6;

/// The frame rate make-video.sh gives FFmpeg for frames at `fps` per unit of simulated time
/// played at `playback` seconds per unit: its awk's fps / playback printed "%.9g" (sph-render
/// passes the playback as "%.17g", run.json the fps exactly), as FFmpeg reads that text.
double video_frame_rate(double fps, double playback) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", fps / playback);
  return std::strtod(text, nullptr);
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

/// The longest checkpoint a resume may read [bytes]: its bytes and the arrays decoded from
/// them (about as many again) must fit in the memory left, less the program's own base.
std::uint64_t checkpoint_read_limit() {
  const std::optional<sph::app::AvailableMemory> available = sph::app::available_memory();
  if (!available) return sph::io::kMaxCheckpointBytes;
  const std::int64_t base = sph::app::estimate_memory({}).base;
  return static_cast<std::uint64_t>(std::max<std::int64_t>(available->bytes - base, 0) / 2);
}

/// Refuses, before the resumed run allocates its arrays, frames and files, a checkpoint
/// whose run needs more memory than the machine has now: the check of a fresh run, on the
/// checkpoint's particles.
void check_resumed_memory(const sph::scene::Scene& scene, const sph::Particles& particles,
                          const sph::io::RunSettings& settings, const fs::path& origin) {
  sph::app::MemoryInputs inputs;
  try {
    inputs = sph::app::memory_inputs(scene, sph::lattice_layout(scene.sim.domain, scene.lattice));
  } catch (const std::invalid_argument& e) {
    throw UsageError(origin.string() + ": " + e.what());
  }
  inputs.render = settings.render;
  inputs.vtk = settings.vtk_every > 0;
  inputs.checkpoint = true;
  sph::app::count_particles(inputs, particles);
  const std::string refusal = sph::app::memory_refusal(inputs, sph::app::available_memory());
  if (!refusal.empty()) throw UsageError(origin.string() + ": " + refusal);
}

/// --threads, at most one per core: the results are bit-identical for any count, and more
/// threads than cores only wait on each other.
int capped_threads(int requested) {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? std::min(requested, static_cast<int>(cores)) : requested;
}

/// The simulation's threads while a frame is drawn or written: one core fewer than the
/// machine has when the run's threads would otherwise take them all, so that the render
/// and writer threads (and llvmpipe's) get a core of their own instead of preempting one
/// thread of a team that then waits for it at every barrier (docs/performance/notes.md,
/// "Frames"); 0 (all of them) when a core is free anyway.
int threads_while_drawing(int run_threads) {
  const auto cores = static_cast<int>(std::thread::hardware_concurrency());
  if (cores <= 0 || run_threads < cores) return 0;
  return std::max(1, cores - 1);
}

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Run::Run(const Options& options) : options_(options) {
  // A resumed run starts from its checkpoint, read whole and checked before the run's
  // folder is touched: the folder first (nothing planted under a name the run reads or
  // writes: a link, FIFO, device or hard link), then the checkpoint, refused before it is
  // read if it is longer than the memory left could decode.
  if (options_.resume) {
    sph::io::check_run_folder(options_.out);
    checkpoint_ = sph::io::read_run_checkpoint(options_.out, checkpoint_read_limit());
  }
  load_scene();
  check_outputs();
}

Run::~Run() = default;

/// The scene and the simulation: every input error is reported before anything is written.
void Run::load_scene() {
  sph::app::MemoryInputs memory;
  const auto memory_check = [&](const sph::scene::Scene& s, const sph::LatticeLayout& layout) {
    memory = check_memory(s, layout, options_);
  };
  scene_ = checkpoint_
               ? resumed_scene(*checkpoint_, options_)
               : sph::scene::load_scene(options_.scene_file, options_.overrides, memory_check);
  if (options_.threads) scene_.sim.threads = capped_threads(*options_.threads);
  try {
    if (checkpoint_) {
      check_resumed_memory(scene_, checkpoint_->state.particles, checkpoint_->settings,
                           options_.out / "checkpoint.bin");
      sim_ = std::make_unique<sph::Simulation>(scene_.sim, std::move(checkpoint_->state));
    } else {
      sph::Particles particles = sph::scene::make_particles(scene_);
      check_memory(scene_, memory, particles);
      sim_ = std::make_unique<sph::Simulation>(scene_.sim, std::move(particles));
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(
        (checkpoint_ ? options_.out / "checkpoint.bin" : options_.scene_file).string() + ": " +
        e.what());
  }
  particle_count_ = sim_->particles().size();

  // What the command line set, or for a resumed run what its checkpoint kept.
  const sph::io::RunSettings* kept = checkpoint_ ? &checkpoint_->settings : nullptr;
  settings_.render = kept ? kept->render : options_.render;
  settings_.max_steps = options_.steps ? *options_.steps : kept ? kept->max_steps : -1;
  settings_.checkpoint_every = options_.checkpoint_every ? *options_.checkpoint_every
                               : kept                    ? kept->checkpoint_every
                                                         : 0.0;
  settings_.vtk_every = options_.vtk_every ? *options_.vtk_every : kept ? kept->vtk_every : 0;
  if (settings_.max_steps >= 0) max_steps_ = settings_.max_steps;
  render_ = settings_.render;
#ifndef SPH_HAVE_RENDER
  if (render_ && !options_.quiet) {
    std::fprintf(stderr,
                 "sph-render: built without the renderer (SPH_BUILD_RENDER=OFF): "
                 "no frames are written\n");
  }
  render_ = false;
#endif
}

/// What the outputs need, checked while nothing is written: a bad name here must not cost
/// the user an earlier run that --force would replace.
void Run::check_outputs() const {
  const std::string where = scene_.source.string() + ": ";
  if (!render_ && scene_.output.video) {
    throw UsageError("output.video needs frames: drop --no-render (or output.video)");
  }
#ifdef SPH_HAVE_RENDER
  if (render_) (void)frame_settings(scene_, 0.0);
#endif
  // What the checkpoint stores, --resume reads back: the scene file's absolute path (as
  // fill_summary_header records it) at most sph::io::kCheckpointMaxPathBytes long. (The
  // name and the resolved scene are bounded by the scene reader, far below theirs.)
  if (!checkpoint_) {
    std::error_code error;
    const std::string path = fs::absolute(options_.scene_file, error).lexically_normal().string();
    if (error || path.size() > sph::io::kCheckpointMaxPathBytes) {
      throw UsageError(where + "the scene file's absolute path is " +
                       (error ? "unknown (" + error.message() + ")"
                              : std::to_string(path.size()) + " bytes long") +
                       ", and a checkpoint stores at most " +
                       std::to_string(sph::io::kCheckpointMaxPathBytes) +
                       " bytes of it (for --resume): run it from a shorter path");
    }
  }
  if (!scene_.output.video) return;
  // make-video.sh's rate, refused here rather than by FFmpeg after the whole run.
  const double rate = video_frame_rate(scene_.output.fps, scene_.output.playback);
  if (!(rate >= kMinVideoRate && rate <= kMaxVideoRate)) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the video would play at %.9g frames a second (output.fps %.9g / "
                  "output.playback %.9g), and FFmpeg (libx264, MP4) encodes %g to %g",
                  rate, scene_.output.fps, scene_.output.playback, kMinVideoRate, kMaxVideoRate);
    throw UsageError(where + "output.playback: " + text +
                     "; set output.playback (--playback; its default is max(1, 3 / t_end)) or "
                     "output.fps");
  }
  const std::string problem = sph::io::output_name_problem(scene_.output.video_name);
  if (!problem.empty()) throw UsageError(where + "output.video_name: " + problem);
  // The video's name in a resumed run's folder: replaced, so never a link or special file.
  if (checkpoint_) sph::io::check_plain_file(options_.out / scene_.output.video_name);
  if (!find_on_path("ffmpeg")) {
    throw UsageError(where +
                     "output.video: ffmpeg not found on PATH (install it, or drop --video)");
  }
  if (!find_script("make-video.sh")) {
    throw UsageError(where + "output.video: scripts/make-video.sh not found");
  }
}

int Run::execute() {
  open_outputs();
  try {
    return finish(step_loop());
  } catch (const std::exception& e) {
    // run.json must not go on saying "running" for a run that ended here.
    summary_.status = "failed";
    summary_.message = e.what();
    try {
      sph::io::write_run_summary(options_.out / "run.json", summary_);
    } catch (const std::exception&) {
      // the error that got us here is the one to report
    }
    throw;
  }
}

/// The output folder, locked: a fresh one, or the resumed run's, cut back to the checkpoint
/// (the CSV is checked against it first, so a mismatch changes nothing).
void Run::open_outputs() {
  if (checkpoint_) {
    lock_ = sph::io::OutputLock(options_.out);
    csv_.emplace(options_.out / "diagnostics.csv", checkpoint_->outputs.csv_rows,
                 checkpoint_->outputs.last_csv_step);
    sph::io::discard_outputs_after(options_.out, sim_->step_count(), checkpoint_->outputs,
                                   scene_.output.dump_every);
    // A video of the run as it was would no longer match: only the one this run makes.
    if (scene_.output.video) sph::io::remove_output_file(options_.out, scene_.output.video_name);
  } else {
    // --force replaces the files a run writes, the video by this run's name only.
    std::vector<std::string> video;
    if (scene_.output.video) video.push_back(scene_.output.video_name);
    lock_ = sph::io::prepare_output_dir(options_.out, options_.force, video);
    csv_.emplace(options_.out / "diagnostics.csv");
  }
  fill_summary_header();
  sph::io::write_run_summary(options_.out / "run.json", summary_);
}

void Run::fill_summary_header() {
  summary_.scene_name = scene_.name;
  summary_.scene_file = checkpoint_ ? checkpoint_->scene_file
                                    : fs::absolute(options_.scene_file).lexically_normal().string();
  summary_.scene_toml = sph::scene::to_toml(scene_);
  summary_.particles = static_cast<std::int64_t>(particle_count_);
  summary_.total_mass = fluid_mass(sim_->particles());
  summary_.t_end = scene_.sim.time.t_end;
  summary_.threads = sim_->threads();
  summary_.pair_sweeps = sph::sweeps::name(sph::sweeps::best_isa());
  summary_.terms = sim_->active_terms();
  const sph::MomentumBudget budget = sph::momentum_budget(summary_.terms, scene_.sim);
  summary_.momentum_conserved = budget.conserved;
  summary_.momentum_note = budget.note;
  summary_.fps = render_ ? scene_.output.fps : 0.0;
}

/// The step-0 outputs (or, resumed, the writers set where the checkpoint left them).
void Run::write_initial_outputs() {
  // The step-0 row: drifts are relative to it (and the frames' colour range derives from it).
  const sph::Simulation& sim = *sim_;
  initial_ = checkpoint_ ? checkpoint_->initial : sim.diagnostics();
  momentum_norm_ =
      checkpoint_ ? checkpoint_->momentum_scale : std::max(momentum_scale(sim.particles()), 1e-300);
#ifdef SPH_HAVE_RENDER
  if (render_) {
    frames_ = std::make_unique<FrameOutput>(scene_, options_.out, initial_.max_speed);
    if (checkpoint_) frames_->restore(checkpoint_->outputs);
  }
#endif
  if (settings_.vtk_every > 0) {
    vtk_.emplace(options_.out,
                 checkpoint_ ? checkpoint_->outputs.vtk : std::vector<sph::io::VtkStep>{});
  }
  last_row_ = initial_;
  if (checkpoint_) {
    // The last row the checkpointed run wrote; its values matter only if it is this state's.
    if (checkpoint_->outputs.last_csv_step == sim.step_count()) last_row_ = sim.diagnostics();
    last_row_.step = checkpoint_->outputs.last_csv_step;
    if (vtk_) vtk_->write_collection();
  } else {
    csv_->write(initial_);
    sph::io::write_particle_dump(sph::io::particle_dump_path(options_.out, 0), sim.particles());
    if (vtk_) vtk_->write(sim.particles(), 0, sim.time());
#ifdef SPH_HAVE_RENDER
    if (frames_) frames_->maybe_render(sim);
#endif
  }
  previous_wall_ = checkpoint_ ? checkpoint_->wall_seconds : 0.0;
  if (checkpoint_ && !options_.quiet) {
    std::printf("%s: resuming at step %lld, t = %.6g\n", scene_.name.c_str(),
                static_cast<long long>(sim.step_count()), sim.time());
  }
}

/// Everything --resume needs to go on from this state, as the outputs stand now: queued
/// frames are written first, so the checkpoint counts none that failed.
void Run::save_checkpoint(double wall_seconds) {
  sph::io::Checkpoint c;
#ifdef SPH_HAVE_RENDER
  if (frames_) {
    frames_->drain();
    frames_->save(c.outputs);
  }
#endif
  c.scene_toml = summary_.scene_toml;
  c.scene_name = scene_.name;
  c.scene_file = summary_.scene_file;
  c.smoothing_length = scene_.sim.smoothing_length;
  c.state = sim_->state();
  c.initial = initial_;
  c.momentum_scale = momentum_norm_;
  c.wall_seconds = wall_seconds;
  c.settings = settings_;
  c.outputs.csv_rows = csv_->rows();
  c.outputs.last_csv_step = last_row_.step;
  if (vtk_) c.outputs.vtk = vtk_->steps();
  sph::io::write_checkpoint(options_.out / "checkpoint.bin", c);
}

fs::path Run::absolute_out() const {
  return fs::absolute(options_.out).lexically_normal();
}

double Run::elapsed() const {
  return now_seconds() - start_;
}

/// Steps until t_end, --steps, a signal or divergence; returns whether it diverged.
bool Run::step_loop() {
  write_initial_outputs();
  sph::Simulation& sim = *sim_;
  // Checkpoints at multiples of --checkpoint-every in simulated time.
  const double every = settings_.checkpoint_every;
  const auto next_checkpoint_after = [every](double t) {
    return (std::floor(t / every * (1.0 + 1e-12)) + 1.0) * every;
  };
  next_checkpoint_ = every > 0 ? next_checkpoint_after(sim.time()) : 0.0;

  interrupts_.emplace();
  Progress progress(!options_.quiet, scene_.sim.time.t_end, max_steps_);
  start_ = now_seconds();
  const double t_end = scene_.sim.time.t_end;
  const auto finished = [&] {
    if (max_steps_ && sim.step_count() >= *max_steps_) return true;
    return sim.time() >= t_end * (1.0 - 1e-12);
  };
  bool diverged = false;
  const int drawing_threads = threads_while_drawing(sim.threads());
  // The thread count follows the load (thread_governor.hpp), timed on the steps run while
  // no frame is drawn: those lend a core to the frames instead.
  ThreadGovernor governor(sim.threads(), !options_.fixed_threads);
  while (!finished() && interrupt_signal() == 0) {
    const bool drawing = frames_ && drawing_threads > 0 && frames_->in_flight();
    const int threads =
        drawing ? std::min(drawing_threads, governor.threads()) : governor.threads();
    sim.set_active_threads(threads);
    const double step_start = now_seconds();
    if (sim.step() != sph::StepStatus::ok) {
      diverged = true;
      break;
    }
    if (!drawing) governor.record(now_seconds() - step_start);
    const bool last = finished();
    write_step_outputs(last);
    if (every > 0 && !last && sim.time() >= next_checkpoint_ * (1.0 - 1e-12)) {
      save_checkpoint(previous_wall_ + elapsed());
      next_checkpoint_ = next_checkpoint_after(sim.time());
    }
    progress.update(sim, previous_wall_ + elapsed(), particle_count_);
  }
  wall_ = previous_wall_ + elapsed();
  summary_.adaptive_threads = governor.enabled();
  summary_.threads_at_end = governor.current();
  summary_.thread_changes = governor.changes();
  progress.done();
  // Interrupted: the state to resume from, taken before the final row, dump and frame
  // (which a resumed run drops again, as the uninterrupted run has none of them).
  if (!diverged && interrupt_signal() != 0) {
    save_checkpoint(wall_);
    interrupted_checkpoint_ = true;
  }
  return diverged;
}

/// The CSV row, dump, .vtp file and frame a step is due to write.
void Run::write_step_outputs(bool last) {
  const sph::Simulation& sim = *sim_;
  const std::int64_t step = sim.step_count();
  if (step % scene_.output.csv_every == 0 || last) {
    last_row_ = sim.diagnostics();
    csv_->write(last_row_);
  }
  const int dump_every = scene_.output.dump_every;
  if (dump_every > 0 && step % dump_every == 0 && !last) {
    sph::io::write_particle_dump(sph::io::particle_dump_path(options_.out, step), sim.particles());
  }
  if (vtk_ && step % settings_.vtk_every == 0 && !last) {
    vtk_->write(sim.particles(), step, sim.time());
  }
#ifdef SPH_HAVE_RENDER
  if (frames_) frames_->maybe_render(sim);
#endif
}

/// How it ended: the final outputs, run.json, the summary, then the charts and video.
int Run::finish(bool diverged) {
  const sph::Simulation& sim = *sim_;
  int exit_code = kExitOk;
  if (diverged) {
    summary_.status = "diverged";
    summary_.message = sim.divergence_reason();
    exit_code = kExitDiverged;
    std::fprintf(stderr, "sph-render: diverged at %s\n", sim.divergence_reason().c_str());
  } else {
    if (last_row_.step != sim.step_count()) {
      last_row_ = sim.diagnostics();
      csv_->write(last_row_);
    }
    sph::io::write_particle_dump(sph::io::particle_dump_path(options_.out, sim.step_count()),
                                 sim.particles());
    if (vtk_) vtk_->write(sim.particles(), sim.step_count(), sim.time());
#ifdef SPH_HAVE_RENDER
    if (frames_) frames_->final_frame(sim);
#endif
    const int signal_number = interrupt_signal();
    if (signal_number != 0) {
      summary_.status = "interrupted";
      summary_.message = signal_number == SIGINT ? "SIGINT" : "SIGTERM";
      exit_code = 128 + signal_number;
    } else {
      // "completed" once the video, if one is asked for, is made too (run_helpers).
      summary_.status = scene_.output.video && render_ ? "running" : "completed";
    }
  }
#ifdef SPH_HAVE_RENDER
  if (frames_) {
    frames_->finish();
    summary_.frames = frames_->frames();
  }
#endif
  fill_summary_totals();
  sph::io::write_run_summary(options_.out / "run.json", summary_);
  if (!options_.quiet) {
    // run.json says "running" until the video is made; the console says where it is.
    sph::io::RunSummary shown = summary_;
    if (shown.status == "running") shown.status = "steps completed, video next";
    print_summary(shown, last_row_.dissipated_energy);
  }
  return run_helpers(exit_code);
}

void Run::fill_summary_totals() {
  const sph::Simulation& sim = *sim_;
  summary_.steps = sim.step_count();
  summary_.time = sim.time();
  summary_.last_dt = sim.last_dt();
  summary_.wall_seconds = wall_;
  summary_.particle_steps_per_second = wall_ > 0 ? static_cast<double>(particle_count_) *
                                                       static_cast<double>(sim.step_count()) / wall_
                                                 : 0.0;
  summary_.force_evaluations = sim.force_evaluations();
  summary_.steps_with_force_violations = sim.steps_with_violations();
  // Where walls or gravity act the fluid may start at rest: then the scale is the larger
  // of the initial and the final sum m |v|.
  const double momentum_denominator =
      summary_.momentum_conserved ? momentum_norm_
                                  : std::max(momentum_norm_, momentum_scale(sim.particles()));
  const sph::EquationOfStateModel eos(scene_.sim.fluid);
  const double sound_speed = std::sqrt(eos.sound_speed_squared(scene_.sim.fluid.rest_density));
  const sph::RelativeDrifts drifts = sph::relative_drifts(initial_, last_row_, momentum_denominator,
                                                          summary_.total_mass, sound_speed);
  summary_.relative_energy_drift = drifts.energy;
  summary_.relative_momentum_drift = drifts.momentum;
  summary_.peak_resident_bytes = sph::app::peak_resident_bytes();
}

/// Charts and video; a chart's failure is reported but keeps the run's status.
int Run::run_helpers(int exit_code) {
  if (options_.plot) {
    if (const auto script = find_script("plot-diagnostics")) {
      // An absolute path after "--": no folder name is read as an option.
      if (run_helper(*script, {"--", absolute_out().string()}, options_.quiet).status != 0) {
        std::fprintf(stderr,
                     "sph-render: warning: scripts/plot-diagnostics failed; "
                     "diagnostics.png not written\n");
      }
    } else {
      std::fprintf(stderr, "sph-render: warning: scripts/plot-diagnostics not found\n");
    }
  }
  if (summary_.status == "running") exit_code = encode_video();
  // Interrupted after the step loop (while the final outputs, the chart or the video were
  // made): the checkpoint of the final state, so --resume makes what is missing.
  if (summary_.status == "interrupted" && !interrupted_checkpoint_) {
    save_checkpoint(wall_);
    interrupted_checkpoint_ = true;
  }
  return exit_code;
}

/// make-video.sh on the frames; run.json says "completed" only once the video is made.
int Run::encode_video() {
  int exit_code = kExitOk;
  const int before = interrupt_signal();
  HelperResult result;
  if (before == 0) {
    const auto script = find_script("make-video.sh");
    if (!script) throw sph::io::IoError(options_.out, "scripts/make-video.sh not found");
    char playback[32];
    std::snprintf(playback, sizeof playback, "%.17g", scene_.output.playback);
    // Absolute paths after "--": no folder name is read as an option (make-video.sh hands
    // FFmpeg only names relative to the folder, so none is read as a pattern or protocol).
    result = run_helper(*script,
                        {"--playback", playback, "--", absolute_out().string(),
                         (absolute_out() / scene_.output.video_name).string()},
                        options_.quiet);
  }
  const int signal_number = before != 0 ? before : result.signal;
  if (signal_number != 0) {
    summary_.status = "interrupted";
    summary_.message =
        std::string(signal_number == SIGINT ? "SIGINT" : "SIGTERM") + " while encoding the video";
    exit_code = 128 + signal_number;
  } else if (result.status != 0) {
    summary_.status = "failed";
    summary_.message =
        "video encoding failed (make-video.sh exit " + std::to_string(result.status) + ")";
    std::fprintf(stderr, "sph-render: %s\n", summary_.message.c_str());
    exit_code = kExitOutput;
  } else {
    summary_.status = "completed";
  }
  sph::io::write_run_summary(options_.out / "run.json", summary_);
  return exit_code;
}

}  // namespace sph::app

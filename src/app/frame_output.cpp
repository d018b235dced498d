#include "app/frame_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "app/options.hpp"
#include "io/io_error.hpp"
#include "io/run_folder.hpp"
#include "render/color_range.hpp"
#include "render/colormap.hpp"

namespace fs = std::filesystem;

namespace sph::app {

sph::render::RenderSettings frame_settings(const sph::scene::Scene& scene,
                                           double initial_max_speed) {
  const std::string where = scene.source.string() + ": ";
  sph::render::RenderSettings settings;
  settings.width = scene.output.width;
  settings.height = scene.output.height;
  const auto mode = sph::render::parse_mode(scene.output.mode);
  if (!mode) throw UsageError(where + "output.mode: unknown mode '" + scene.output.mode + "'");
  const auto quantity = sph::render::parse_quantity(scene.output.color);
  if (!quantity) {
    throw UsageError(where + "output.color: unknown quantity '" + scene.output.color + "'");
  }
  settings.mode = *mode;
  settings.quantity = *quantity;
  settings.colormap = scene.output.colormap == "auto" ? "" : scene.output.colormap;
  if (!settings.colormap.empty()) {
    try {
      (void)sph::render::find_colormap(settings.colormap);
    } catch (const std::invalid_argument& e) {
      throw UsageError(where + "output.colormap: " + e.what());
    }
  }
  settings.has_range = scene.output.has_color_range;
  settings.range_min = scene.output.color_min;
  settings.range_max = scene.output.color_max;
  settings.symmetric_range = scene.output.color_range_symmetric;
  if (settings.symmetric_range) settings.range_centre = scene.output.color_centre;
  double wall_speed = 0.0;  // a sliding (generalised) wall drives a flow from rest
  if (scene.sim.walls.generalised()) {
    for (const double v : scene.sim.walls.side_speed)
      wall_speed = std::max(wall_speed, std::abs(v));
  }
  sph::render::set_flow_scales(settings, scene.sim.fluid, scene.sim.domain, initial_max_speed,
                               wall_speed);
  settings.rest_density = scene.sim.fluid.rest_density;
  settings.label = scene.output.color;
  if (scene.output.units == "SI") {
    settings.time_unit = std::string("s");  // (a literal trips GCC 12's -Wrestrict)
    settings.value_unit = sph::render::si_unit(*quantity);
  }
  settings.arrows = scene.output.arrows;
  if (const std::string problem = sph::render::check_settings(settings); !problem.empty()) {
    throw UsageError(where + "[output]: " + problem);
  }
  return settings;
}

void copy_frame_arrays(const sph::Particles& from, sph::render::Quantity quantity,
                       sph::Particles& to) {
  using sph::render::Quantity;
  const auto copy_if = [](bool wanted, const auto& source, auto& target) {
    if (wanted) {
      target = source;
    } else {
      target.clear();
    }
  };
  to.x = from.x;
  to.y = from.y;
  to.mass = from.mass;
  to.density = from.density;
  to.kind = from.kind;
  // Velocities always: speed, vorticity and the arrows draw them, and the automatic colour
  // range of every quantity reads the flow's divergence (render::compressive_fraction).
  to.vx = from.vx;
  to.vy = from.vy;
  copy_if(quantity == Quantity::pressure, from.pressure, to.pressure);
  copy_if(quantity == Quantity::dye, from.dye, to.dye);
  copy_if(quantity == Quantity::id, from.id, to.id);
}

FrameOutput::FrameOutput(const sph::scene::Scene& scene, const fs::path& dir,
                         double initial_max_speed)
    : dir_(dir / "frames"), settings_(frame_settings(scene, initial_max_speed)) {
  schedule_ = std::make_unique<sph::render::FrameSchedule>(scene.output.fps);
  writer_ = std::make_unique<sph::render::FrameWriter>();
  start(settings_);
  sph::io::make_run_subfolder(dir_);  // never through a link planted in the folder
}

FrameOutput::~FrameOutput() {
  {
    std::lock_guard lock(mutex_);
    queue_.clear();
  }
  stop();
}

/// The render thread: creates the renderer (and so its GL context) on itself, says whether
/// it could, then draws the queued jobs until stop() finds the queue empty.
void FrameOutput::render_loop(const sph::render::RenderSettings& settings) {
  std::optional<sph::render::Renderer> renderer;
  try {
    renderer.emplace(settings);
  } catch (...) {
    std::lock_guard lock(mutex_);
    startup_error_ = std::current_exception();
  }
  {
    std::lock_guard lock(mutex_);
    ready_ = true;
  }
  done_.notify_all();
  if (!renderer) return;
  std::unique_lock lock(mutex_);
  for (;;) {
    work_.wait(lock, [this] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping, and every job drawn
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    done_.notify_all();
    render_job(*renderer, job);
    lock.lock();
    busy_ = false;
    spare_.push_back(std::move(job.particles));
    done_.notify_all();
  }
}

/// Draws `job` and hands the image to the writer (called on the render thread, without the
/// lock); a failure is kept in error_ and drops the jobs still queued.
void FrameOutput::render_job(sph::render::Renderer& renderer, Job& job) {
  std::string failure;
  std::optional<std::pair<double, double>> range;
  try {
    job.input.particles = &job.particles;
    sph::render::Image image = renderer.render(job.input);
    range = renderer.range();
    writer_->submit(std::move(image), job.path);
  } catch (const std::exception& e) {
    failure = job.path.filename().string() + ": " + e.what();
  }
  std::lock_guard lock(mutex_);
  if (range) range_ = range;
  if (!failure.empty() && error_.empty()) {
    error_ = failure;
    queue_.clear();
  }
}

void FrameOutput::start(const sph::render::RenderSettings& settings) {
  {
    std::lock_guard lock(mutex_);
    stopping_ = ready_ = false;
    startup_error_ = nullptr;
    range_.reset();
    if (settings.has_range) range_ = std::pair{settings.range_min, settings.range_max};
  }
  thread_ = std::thread([this, settings] { render_loop(settings); });
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return ready_; });
  if (startup_error_) {
    lock.unlock();
    thread_.join();
    std::rethrow_exception(startup_error_);
  }
}

/// Draws what is queued, then ends the render thread.
void FrameOutput::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FrameOutput::throw_if_failed() const {
  std::string failure;
  {
    std::lock_guard lock(mutex_);
    failure = error_;
  }
  if (failure.empty()) failure = writer_->error();
  if (!failure.empty()) throw sph::io::IoError(dir_, failure);
}

bool FrameOutput::in_flight() const {
  {
    std::lock_guard lock(mutex_);
    if (!queue_.empty() || busy_) return true;
  }
  // writer_ is replaced only by drain(), on this (the simulation's) thread.
  return !writer_->idle();
}

void FrameOutput::maybe_render(const sph::Simulation& sim) {
  if (!schedule_->due(sim.time())) return;
  schedule_->advance_past(sim.time());  // a long step skips frames
  submit(sim);
}

void FrameOutput::final_frame(const sph::Simulation& sim) {
  if (last_time_ == sim.time()) return;
  submit(sim);
  schedule_->advance();
}

void FrameOutput::finish() {
  stop();
  throw_if_failed();
  try {
    writer_->finish();
  } catch (const std::exception&) {
  }
  throw_if_failed();
}

void FrameOutput::drain() {
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return (queue_.empty() && !busy_) || !error_.empty(); });
  }
  throw_if_failed();
  // The render thread is idle: the writer is the simulation's until the next job.
  try {
    writer_->finish();
  } catch (const std::exception&) {
  }
  throw_if_failed();
  writer_ = std::make_unique<sph::render::FrameWriter>();
}

void FrameOutput::save(sph::io::OutputProgress& progress) const {
  progress.frames = frames_;
  progress.frame_schedule = schedule_->next_index();
  progress.last_frame_time = last_time_;
  std::lock_guard lock(mutex_);
  progress.has_color_range = range_.has_value();
  if (range_) std::tie(progress.color_min, progress.color_max) = *range_;
}

void FrameOutput::restore(const sph::io::OutputProgress& progress) {
  frames_ = progress.frames;
  schedule_->resume_at(progress.frame_schedule);
  last_time_ = progress.last_frame_time;
  if (progress.has_color_range && !settings_.has_range) {
    // The range the first frame chose, not one from the state resumed at.
    settings_.has_range = true;
    settings_.range_min = progress.color_min;
    settings_.range_max = progress.color_max;
    stop();
    start(settings_);
  }
}

void FrameOutput::submit(const sph::Simulation& sim) {
  throw_if_failed();
  Job job;
  {
    std::lock_guard lock(mutex_);
    if (!spare_.empty()) {
      job.particles = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  copy_frame_arrays(sim.particles(), settings_.quantity, job.particles);
  const auto& p = sim.params();
  job.input.width = p.domain.width;
  job.input.height = p.domain.height;
  job.input.smoothing_length = p.smoothing_length;
  job.input.time = sim.time();
  job.input.periodic_x = p.domain.periodic_x;
  job.input.periodic_y = p.domain.periodic_y;
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(frames_));
  job.path = dir_ / name;
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return queue_.size() < kFrameQueueDepth || !error_.empty(); });
    if (error_.empty()) queue_.push_back(std::move(job));
  }
  throw_if_failed();
  work_.notify_one();
  ++frames_;
  last_time_ = sim.time();
}

}  // namespace sph::app

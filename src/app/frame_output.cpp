#include "app/frame_output.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <tuple>

#include "app/options.hpp"
#include "io/io_error.hpp"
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
  sph::render::set_flow_scales(settings, scene.sim.fluid, scene.sim.domain, initial_max_speed);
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

FrameOutput::FrameOutput(const sph::scene::Scene& scene, const fs::path& dir,
                         double initial_max_speed)
    : dir_(dir / "frames") {
  renderer_ = std::make_unique<sph::render::Renderer>(frame_settings(scene, initial_max_speed));
  schedule_ = std::make_unique<sph::render::FrameSchedule>(scene.output.fps);
  writer_ = std::make_unique<sph::render::FrameWriter>();
  fs::create_directories(dir_);
}

void FrameOutput::maybe_render(const sph::Simulation& sim) {
  if (!schedule_->due(sim.time())) return;
  schedule_->advance_past(sim.time());  // a long step skips frames
  render(sim);
}

void FrameOutput::final_frame(const sph::Simulation& sim) {
  if (last_time_ == sim.time()) return;
  render(sim);
  schedule_->advance();
}

void FrameOutput::finish() {
  try {
    writer_->finish();
  } catch (const std::exception&) {
  }
  if (!writer_->error().empty()) throw sph::io::IoError(dir_, writer_->error());
}

void FrameOutput::drain() {
  finish();
  writer_ = std::make_unique<sph::render::FrameWriter>();
}

void FrameOutput::save(sph::io::OutputProgress& progress) const {
  progress.frames = frames_;
  progress.frame_schedule = schedule_->next_index();
  progress.last_frame_time = last_time_;
  const auto range = renderer_->range();
  progress.has_color_range = range.has_value();
  if (range) std::tie(progress.color_min, progress.color_max) = *range;
}

void FrameOutput::restore(const sph::io::OutputProgress& progress) {
  frames_ = progress.frames;
  schedule_->resume_at(progress.frame_schedule);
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

void FrameOutput::render(const sph::Simulation& sim) {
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
  writer_->submit(renderer_->render(input), dir_ / name);
  if (!writer_->error().empty()) throw sph::io::IoError(dir_, writer_->error());
  ++frames_;
  last_time_ = sim.time();
}

}  // namespace sph::app

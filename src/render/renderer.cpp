#include "render/renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/arrows.hpp"
#include "render/color_range.hpp"
#include "render/colorbar_layout.hpp"
#include "render/colormap.hpp"
#include "render/field_sums.hpp"
#include "render/gl_program.hpp"
#include "render/text.hpp"
#include "sph/vorticity.hpp"

#ifndef SPH_RENDER_SOURCE_SHADER_DIR
#define SPH_RENDER_SOURCE_SHADER_DIR ""
#endif

// LeakSanitizer (SPH_SANITIZE builds): Mesa 22.3's OSMesa keeps the buffer it allocates in
// the first OSMesaMakeCurrent after OSMesaDestroyContext (~200 bytes per context). That is
// Mesa's, not ours; suppress it for every program that renders. Unused without LSan.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}

namespace sph::render {

namespace {

constexpr float min_weight = 1e-6f;  // sum V W below this: no particle within 2h (q < 2)

/// Throws std::invalid_argument if the frame cannot be drawn with `quantity`.
void check_frame(const FrameInput& frame, Quantity quantity) {
  if (!frame.particles) throw std::invalid_argument("render: no particles");
  const Particles& p = *frame.particles;
  const std::size_t n = p.size();
  if (p.y.size() != n || p.mass.size() != n || p.density.size() != n ||
      (!p.kind.empty() && p.kind.size() != n) ||
      ((quantity == Quantity::speed || quantity == Quantity::vorticity) &&
       (p.vx.size() != n || p.vy.size() != n)) ||
      (quantity == Quantity::pressure && p.pressure.size() != n) ||
      (quantity == Quantity::id && p.id.size() != n) ||
      (quantity == Quantity::dye && p.dye.size() != n) ||
      (quantity == Quantity::vorticity && !frame.custom_values.empty() &&
       frame.custom_values.size() != n) ||
      (quantity == Quantity::custom && frame.custom_values.size() != n)) {
    throw std::invalid_argument("render: particle arrays (or custom values) differ in size");
  }
  if (!(frame.width > 0.0) || !(frame.height > 0.0) || !(frame.smoothing_length > 0.0)) {
    throw std::invalid_argument("render: box size and smoothing length must be positive");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.mass[i] > 0.0) || !(p.density[i] > 0.0)) {
      throw std::invalid_argument("render: particle " + std::to_string(i) +
                                  " has non-positive mass or density");
    }
  }
}

/// The accumulation grid's spacing in pixels (RenderSettings::field_subsampling) for a
/// smoothing length of h_px pixels.
int field_scale(const RenderSettings& settings, double h_px) {
  if (settings.field_subsampling != 0) return settings.field_subsampling;
  for (int scale : {4, 2}) {
    if (h_px / scale >= min_texels_per_h) return scale;
  }
  return 1;
}

}  // namespace

std::string_view to_string(Mode mode) {
  return mode == Mode::field ? "field" : "particles";
}

std::string_view to_string(Quantity quantity) {
  switch (quantity) {
    case Quantity::density:
      return "density";
    case Quantity::speed:
      return "speed";
    case Quantity::pressure:
      return "pressure";
    case Quantity::vorticity:
      return "vorticity";
    case Quantity::dye:
      return "dye";
    case Quantity::id:
      return "id";
    case Quantity::custom:
      return "custom";
  }
  return "?";
}

std::optional<Mode> parse_mode(std::string_view name) {
  if (name == "field") return Mode::field;
  if (name == "particles") return Mode::particles;
  return std::nullopt;
}

std::optional<Quantity> parse_quantity(std::string_view name) {
  for (Quantity q : {Quantity::density, Quantity::speed, Quantity::pressure, Quantity::vorticity,
                     Quantity::dye, Quantity::id, Quantity::custom}) {
    if (to_string(q) == name) return q;
  }
  return std::nullopt;
}

std::string check_settings(const RenderSettings& s) {
  const auto size_ok = [](int pixels) {
    return pixels >= min_frame_size && pixels <= max_frame_size && pixels % 2 == 0;
  };
  if (!size_ok(s.width) || !size_ok(s.height)) {
    return "frame size must be even and lie in [" + std::to_string(min_frame_size) + ", " +
           std::to_string(max_frame_size) + "] (H.264 yuv420p), got " + std::to_string(s.width) +
           "x" + std::to_string(s.height);
  }
  if (s.mode != Mode::field && s.mode != Mode::particles) return "unknown render mode";
  if (to_string(s.quantity) == "?") return "unknown render quantity";
  if (s.has_range && !(std::isfinite(s.range_min) && std::isfinite(s.range_max) &&
                       std::isfinite(s.range_max - s.range_min) && s.range_max > s.range_min)) {
    return "colour range needs finite range_min < range_max (and a finite span)";
  }
  if (!(s.rest_density > 0.0) || !std::isfinite(s.rest_density)) {
    return "rest_density must be positive and finite";
  }
  if (std::isinf(s.range_centre)) return "colour range centre must be finite";
  if (!(s.flow_speed >= 0.0 && s.sound_speed >= 0.0) || !std::isfinite(s.flow_speed) ||
      !std::isfinite(s.sound_speed)) {
    return "flow_speed and sound_speed must be finite and >= 0";
  }
  if (s.arrow_cells < 4 || s.arrow_cells > 256) return "arrow_cells must lie in [4, 256]";
  if (s.field_subsampling != 0 && s.field_subsampling != 1 && s.field_subsampling != 2 &&
      s.field_subsampling != 4) {
    return "field_subsampling must be 0 (automatic), 1, 2 or 4";
  }
  if (!s.colormap.empty()) {
    try {
      find_colormap(s.colormap);
    } catch (const std::invalid_argument& e) {
      return e.what();  // names the known maps
    }
  }
  return "";
}

std::filesystem::path Renderer::find_shader_dir(const RenderSettings& settings) {
  if (!settings.shader_dir.empty()) return settings.shader_dir;
  if (const char* env = std::getenv("SPH_SHADER_DIR"); env && *env) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "sph2d" / "shaders";
    if (std::filesystem::exists(installed / "field_resolve.frag", ec)) return installed;
  }
  return SPH_RENDER_SOURCE_SHADER_DIR;
}

struct Renderer::Impl {
  RenderSettings settings;
  const Colormap* colormap = nullptr;
  detail::OwnedContext context;  // drawing goes to FBOs
  GLuint resolve_program = 0, disc_program = 0;
  GLuint vao = 0, point_vao = 0, empty_vao = 0, corner_vbo = 0, instance_vbo = 0;
  GLuint colormap_texture = 0;
  GLuint accum_texture = 0, colour_texture = 0, colour_fbo = 0;
  // The colour target is the field plus a border of margin_px on every side, wide enough to
  // hold the centre of any disc that reaches into the field: GL drops a point sprite whose
  // centre is outside the viewport, and ghost copies have theirs outside the box.
  int field_width = 0, field_height = 0, margin_px = -1;
  int target_width = 0, target_height = 0;
  // The field's sums: texel (i, j) holds them at the field's pixel coordinate
  // (scale (i - 1/2), scale (j - 1/2)), so the grid is anchored to the box whatever the
  // margin, with one texel beyond the field on every side for the bilinear resolve.
  int accum_scale = 0, accum_width = 0, accum_height = 0;
  float max_point_size = 1.0f;  // GL_POINT_SIZE_RANGE[1]; larger sprites are drawn as quads
  GLint max_texture_size = 0;
  std::optional<std::pair<double, double>> range;
  std::optional<detail::FrameLayout> layout;
  std::unique_ptr<detail::TextRasterizer> text;
  std::vector<float> instances;  // scratch: x, y, value, volume or radius
  std::vector<float> wall_instances;
  detail::FieldSums sums;  // the field's sums on the CPU, buffers kept between frames
  std::vector<unsigned char> readback;
  std::vector<double> derived;  // per-particle values the renderer computes (vorticity)

  explicit Impl(const RenderSettings& s);
  ~Impl();
  void create_gl_objects();
  void make_current();
  void resize_targets(int fw, int fh, int margin, int scale);
  void set_geometry_uniforms(GLuint program, const FrameInput& frame) const;
  double range_centre() const { return 0.5 * (range->first + range->second); }
  double build_instances(const FrameInput& frame, double pixel_size);
  void draw_field(const FrameInput& frame);
  void draw_instances(const std::vector<float>& data, bool points);
  void draw_discs(const FrameInput& frame, const std::vector<float>& data,
                  const glm::mat4& projection, double max_radius, bool flat);
  void read_field(Image& image);
  std::pair<double, double> choose_range(const FrameInput& frame) const;
};

Renderer::Impl::Impl(const RenderSettings& s) : settings(s) {
  if (const std::string problem = check_settings(s); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  const bool signed_default = s.quantity == Quantity::density || s.quantity == Quantity::vorticity;
  const std::string name =
      !s.colormap.empty() ? s.colormap : (signed_default ? "coolwarm" : "viridis");
  colormap = &find_colormap(name);
  settings.colormap = name;
  if (settings.label.empty()) {
    settings.label = settings.quantity == Quantity::speed
                         ? "speed |v|"
                         : std::string(to_string(settings.quantity));
  }
  if (!settings.value_unit.empty()) settings.label += " [" + settings.value_unit + "]";
  if (s.has_range) range = std::pair{s.range_min, s.range_max};
  if (s.draw_colorbar || s.draw_time) {
    // A thirtieth of the shorter side, and no less than a sixtieth of the longer, so that a
    // thin frame (a 5:1 box) keeps labels as readable as a square frame of its width's half.
    const double size =
        std::max(std::min(s.width, s.height) / 30.0, std::max(s.width, s.height) / 60.0);
    const int font_px = std::clamp(static_cast<int>(std::lround(size)), 10, 48);
    text = std::make_unique<detail::TextRasterizer>(
        s.font.empty() ? detail::default_font_path() : s.font, font_px);
  }
  context.create();
  make_current();
  const auto dir = Renderer::find_shader_dir(settings);
  resolve_program =
      detail::link_program(dir, "fullscreen.vert", {"colormap.glsl", "field_resolve.frag"});
  disc_program = detail::link_program(dir, "disc.vert", {"colormap.glsl", "disc.frag"});
  create_gl_objects();
}

void Renderer::Impl::create_gl_objects() {
  // Colour map: 256 x 1 float texels read with texelFetch (exact table values).
  glGenTextures(1, &colormap_texture);
  glBindTexture(GL_TEXTURE_2D, colormap_texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, static_cast<GLsizei>(colormap->table.size()), 1, 0,
               GL_RGB, GL_FLOAT, colormap->table.data());

  // The unit quad's corners, drawn as a 4-vertex strip per instance.
  const float corners[] = {-1.0f, -1.0f, 1.0f, -1.0f, -1.0f, 1.0f, 1.0f, 1.0f};
  glGenVertexArrays(1, &vao);
  glGenVertexArrays(1, &empty_vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &corner_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, corner_vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glGenBuffers(1, &instance_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glVertexAttribDivisor(1, 1);
  // Point sprites: the same particle buffer, one vertex per particle.
  glGenVertexArrays(1, &point_vao);
  glBindVertexArray(point_vao);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glBindVertexArray(0);
  GLfloat point_range[2] = {1.0f, 1.0f};
  glGetFloatv(GL_POINT_SIZE_RANGE, point_range);
  max_point_size = point_range[1];
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture_size);
  glEnable(GL_PROGRAM_POINT_SIZE);

  glDisable(GL_DITHER);
  glDisable(GL_DEPTH_TEST);
  detail::check_gl("renderer set-up");
}

Renderer::Impl::~Impl() {
  if (!context.valid()) return;
  // Not make_current(): a destructor must not throw; if this fails, GL frees with the context.
  (void)context.make_current();
  const GLuint textures[] = {colormap_texture, accum_texture, colour_texture};
  glDeleteTextures(3, textures);
  glDeleteFramebuffers(1, &colour_fbo);
  const GLuint buffers[] = {corner_vbo, instance_vbo};
  glDeleteBuffers(2, buffers);
  const GLuint vaos[] = {vao, point_vao, empty_vao};
  glDeleteVertexArrays(3, vaos);
  glDeleteProgram(resolve_program);
  glDeleteProgram(disc_program);
  // `context` is destroyed after this.
}

void Renderer::Impl::make_current() {
  if (!context.make_current()) {
    throw std::runtime_error(std::string("cannot make the ") + detail::gl_backend() +
                             " context current");
  }
}

void Renderer::Impl::resize_targets(int fw, int fh, int margin, int scale) {
  if (fw == field_width && fh == field_height && margin == margin_px && scale == accum_scale) {
    return;
  }
  const int w = fw + 2 * margin, h = fh + 2 * margin;
  const int aw = (fw + scale - 1) / scale + 2, ah = (fh + scale - 1) / scale + 2;
  if (w > max_texture_size || h > max_texture_size || aw > max_texture_size ||
      ah > max_texture_size) {
    throw std::runtime_error("render target " + std::to_string(w) + "x" + std::to_string(h) +
                             " exceeds GL_MAX_TEXTURE_SIZE (particle discs too large for "
                             "the frame)");
  }
  const GLuint textures[] = {accum_texture, colour_texture};
  glDeleteTextures(2, textures);
  glDeleteFramebuffers(1, &colour_fbo);
  auto make_texture = [](int tw, int th, GLenum format, GLenum type, GLenum internal,
                         GLuint& texture) {
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexImage2D(GL_TEXTURE_2D, 0, static_cast<GLint>(internal), tw, th, 0, format, type, nullptr);
  };
  // The field's sums (sum V A W, sum V W), computed on the CPU and uploaded every frame.
  make_texture(aw, ah, GL_RG, GL_FLOAT, GL_RG32F, accum_texture);
  make_texture(w, h, GL_RGBA, GL_UNSIGNED_BYTE, GL_RGBA8, colour_texture);
  glGenFramebuffers(1, &colour_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, colour_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_texture, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("render target is incomplete");
  }
  field_width = fw;
  field_height = fh;
  margin_px = margin;
  target_width = w;
  target_height = h;
  accum_scale = scale;
  accum_width = aw;
  accum_height = ah;
  detail::check_gl("render targets");
}

double Renderer::Impl::build_instances(const FrameInput& frame, double pixel_size) {
  const Particles& p = *frame.particles;
  const double h = frame.smoothing_length;
  const bool field = settings.mode == Mode::field;
  instances.clear();
  wall_instances.clear();
  double max_radius = 0.0;  // largest disc [length]
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool wall = !p.kind.empty() && p.kind[i] == ParticleKind::wall;
    const double volume = p.mass[i] / p.density[i];
    const double radius = std::max(0.5 * std::sqrt(volume), 0.75 * pixel_size);
    // Walls never add to the field; they are grey discs on top in both modes.
    const bool splat = field && !wall;
    const double reach = splat ? 2.0 * h : radius;
    if (!splat) max_radius = std::max(max_radius, radius);
    // Values relative to the range's centre keep single precision where it matters (a
    // density of 1000 varying by 0.1 %); the shaders see the range shifted the same way.
    const double value = wall ? 0.0 : drawn_value(frame, settings.quantity, i) - range_centre();
    auto& out = wall ? wall_instances : instances;
    // Ghost copies across periodic edges, so the picture wraps without a seam.
    const double xs[3] = {
        p.x[i], frame.periodic_x && p.x[i] < reach ? p.x[i] + frame.width : NAN,
        frame.periodic_x && p.x[i] > frame.width - reach ? p.x[i] - frame.width : NAN};
    const double ys[3] = {
        p.y[i], frame.periodic_y && p.y[i] < reach ? p.y[i] + frame.height : NAN,
        frame.periodic_y && p.y[i] > frame.height - reach ? p.y[i] - frame.height : NAN};
    for (double x : xs) {
      if (std::isnan(x)) continue;
      for (double y : ys) {
        if (std::isnan(y)) continue;
        out.push_back(static_cast<float>(x));
        out.push_back(static_cast<float>(y));
        out.push_back(static_cast<float>(value));
        out.push_back(static_cast<float>(splat ? volume : radius));
      }
    }
  }
  return max_radius;
}

void Renderer::Impl::set_geometry_uniforms(GLuint program, const FrameInput& frame) const {
  glUniform2f(glGetUniformLocation(program, "u_world_per_px"),
              static_cast<float>(frame.width / field_width),
              static_cast<float>(frame.height / field_height));
  glUniform1f(glGetUniformLocation(program, "u_margin_px"), static_cast<float>(margin_px));
}

void Renderer::Impl::draw_instances(const std::vector<float>& data, bool points) {
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(),
               GL_STREAM_DRAW);
  const auto count = static_cast<GLsizei>(data.size() / 4);
  if (points) {
    glBindVertexArray(point_vao);
    glDrawArrays(GL_POINTS, 0, count);
  } else {
    glBindVertexArray(vao);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, count);
  }
}

void Renderer::Impl::draw_field(const FrameInput& frame) {
  const auto [lo, hi] = *range;
  // Pass 1: the sums at the accumulation grid's points, texel (i, j) at the field's pixel
  // coordinate accum_scale (i - 1/2, j - 1/2), pixel coordinate (0, 0) being the box's
  // corner.
  const double world_per_px_x = frame.width / field_width;
  const double world_per_px_y = frame.height / field_height;
  detail::SampleGrid grid;
  grid.width = accum_width;
  grid.height = accum_height;
  grid.step_x = accum_scale * world_per_px_x;
  grid.step_y = accum_scale * world_per_px_y;
  grid.x0 = -0.5 * grid.step_x;
  grid.y0 = -0.5 * grid.step_y;
  const std::vector<float>& field_sums = sums.accumulate(instances, frame.smoothing_length, grid);
  glBindTexture(GL_TEXTURE_2D, accum_texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, accum_width, accum_height, GL_RG, GL_FLOAT,
                  field_sums.data());

  // Pass 2: both sums interpolated at every pixel, Shepard normalisation and colour map
  // into the 8-bit target.
  // Only the field's pixels: the margin is never read back (walls' discs drawn there are
  // cut at the field's edge too).
  glBindFramebuffer(GL_FRAMEBUFFER, colour_fbo);
  glViewport(margin_px, margin_px, field_width, field_height);
  glUseProgram(resolve_program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, accum_texture);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, colormap_texture);
  glUniform1i(glGetUniformLocation(resolve_program, "u_accum"), 0);
  glUniform1i(glGetUniformLocation(resolve_program, "u_colormap"), 1);
  glUniform1f(glGetUniformLocation(resolve_program, "u_range_min"),
              static_cast<float>(lo - range_centre()));
  glUniform1f(glGetUniformLocation(resolve_program, "u_range_max"),
              static_cast<float>(hi - range_centre()));
  glUniform1f(glGetUniformLocation(resolve_program, "u_min_weight"), min_weight);
  glUniform1f(glGetUniformLocation(resolve_program, "u_scale"), static_cast<float>(accum_scale));
  glUniform1f(glGetUniformLocation(resolve_program, "u_margin_px"), static_cast<float>(margin_px));
  glUniform3f(glGetUniformLocation(resolve_program, "u_background"), colormap->empty[0] / 255.0f,
              colormap->empty[1] / 255.0f, colormap->empty[2] / 255.0f);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

void Renderer::Impl::draw_discs(const FrameInput& frame, const std::vector<float>& data,
                                const glm::mat4& projection, double max_radius, bool flat) {
  if (data.empty()) return;
  const auto [lo, hi] = *range;
  const double px_per_world = field_width / frame.width;
  glBindFramebuffer(GL_FRAMEBUFFER, colour_fbo);
  glViewport(0, 0, target_width, target_height);
  glUseProgram(disc_program);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, colormap_texture);
  glUniform1i(glGetUniformLocation(disc_program, "u_colormap"), 1);
  glUniformMatrix4fv(glGetUniformLocation(disc_program, "u_projection"), 1, GL_FALSE,
                     glm::value_ptr(projection));
  glUniform1f(glGetUniformLocation(disc_program, "u_px_per_world"),
              static_cast<float>(px_per_world));
  const bool points = 2.0 * max_radius * px_per_world + 2.0 <= max_point_size;
  glUniform1i(glGetUniformLocation(disc_program, "u_points"), points ? 1 : 0);
  set_geometry_uniforms(disc_program, frame);
  glUniform1f(glGetUniformLocation(disc_program, "u_range_min"),
              static_cast<float>(lo - range_centre()));
  glUniform1f(glGetUniformLocation(disc_program, "u_range_max"),
              static_cast<float>(hi - range_centre()));
  glUniform1i(glGetUniformLocation(disc_program, "u_flat"), flat ? 1 : 0);
  glUniform3f(glGetUniformLocation(disc_program, "u_flat_colour"), wall_rgb[0] / 255.0f,
              wall_rgb[1] / 255.0f, wall_rgb[2] / 255.0f);
  draw_instances(data, points);
}

Renderer::Renderer(const RenderSettings& settings) : impl_(std::make_unique<Impl>(settings)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::Impl::read_field(Image& image) {
  const PixelRect& field = layout->field;
  readback.resize(4 * static_cast<std::size_t>(field.width) * field.height);
  glBindFramebuffer(GL_FRAMEBUFFER, colour_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(margin_px, margin_px, field.width, field.height, GL_RGBA, GL_UNSIGNED_BYTE,
               readback.data());
  detail::check_gl("render");
  for (int row = 0; row < field.height; ++row) {
    // GL row 0 is the bottom (y = 0); image row 0 is the top.
    const unsigned char* src =
        readback.data() + 4 * static_cast<std::size_t>(field.height - 1 - row) * field.width;
    std::uint8_t* dst = image.pixel(field.x, field.y + row);
    for (int col = 0; col < field.width; ++col) {
      dst[3 * col] = src[4 * col];
      dst[3 * col + 1] = src[4 * col + 1];
      dst[3 * col + 2] = src[4 * col + 2];
    }
  }
}

std::pair<double, double> Renderer::Impl::choose_range(const FrameInput& frame) const {
  AutoRangeInput in;
  in.quantity = settings.quantity;
  in.symmetric =
      settings.symmetric_range || (settings.quantity == Quantity::density && colormap->diverging);
  in.centre = settings.range_centre;
  in.rest_density = settings.rest_density;
  in.flow_speed = settings.flow_speed;
  in.sound_speed = settings.sound_speed;
  in.box_size = std::min(frame.width, frame.height);
  const Quantity q = settings.quantity;
  if ((q == Quantity::density || q == Quantity::pressure) && settings.flow_speed > 0.0) {
    in.compressive = compressive_fraction(frame);
  }
  return auto_color_range(fluid_values(frame, settings.quantity), in);
}

Image Renderer::render(const FrameInput& given) {
  Impl& s = *impl_;
  check_frame(given, s.settings.quantity);
  FrameInput frame = given;
  if (s.settings.quantity == Quantity::vorticity && frame.custom_values.empty()) {
    const sph::Domain domain{frame.width, frame.height, frame.periodic_x, frame.periodic_y};
    s.derived = sph::vorticity(*frame.particles, domain, frame.smoothing_length);
    frame.custom_values = s.derived;
  }
  s.make_current();
  if (!s.range) s.range = s.choose_range(frame);
  if (!s.layout) {
    s.layout =
        detail::compute_layout(s.settings, s.text.get(), *s.range, frame.width / frame.height);
  }
  const PixelRect& field = s.layout->field;
  const double pixel_size = frame.width / field.width;  // [length/pixel]
  const double max_radius = s.build_instances(frame, pixel_size);
  // The border holds the discs' centres (walls in field mode); the field's sums have their
  // own grid.
  const double reach = max_radius;
  s.resize_targets(field.width, field.height, static_cast<int>(std::ceil(reach / pixel_size)) + 2,
                   s.settings.mode == Mode::field
                       ? field_scale(s.settings, frame.smoothing_length / pixel_size)
                       : 1);

  // Box [0, W] x [0, H] onto the field's pixels, plus the margin on every side.
  const double mx = s.margin_px * frame.width / field.width;
  const double my = s.margin_px * frame.height / field.height;
  const glm::mat4 projection =
      glm::ortho(static_cast<float>(-mx), static_cast<float>(frame.width + mx),
                 static_cast<float>(-my), static_cast<float>(frame.height + my));
  if (s.settings.mode == Mode::field) {
    s.draw_field(frame);
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, s.colour_fbo);
    glViewport(0, 0, s.target_width, s.target_height);
    glClearColor(s.colormap->empty[0] / 255.0f, s.colormap->empty[1] / 255.0f,
                 s.colormap->empty[2] / 255.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    s.draw_discs(frame, s.instances, projection, max_radius, false);
  }
  s.draw_discs(frame, s.wall_instances, projection, max_radius, true);

  Image image(s.settings.width, s.settings.height, background_rgb[0], background_rgb[1],
              background_rgb[2]);
  s.read_field(image);
  if (s.settings.arrows) detail::draw_arrows(image, s.layout->field, frame, s.settings.arrow_cells);
  detail::draw_decorations(image, *s.layout, s.settings, s.text.get(), *s.colormap, frame.time);
  // Thick enough to see, thin enough for the margin beside the field (at least 4 px).
  detail::draw_closed_edges(image, s.layout->field, frame.periodic_x, frame.periodic_y, 3);
  return image;
}

std::optional<std::pair<double, double>> Renderer::range() const {
  return impl_->range;
}

std::optional<PixelRect> Renderer::field_rect() const {
  if (!impl_->layout) return std::nullopt;
  return impl_->layout->field;
}

const RenderSettings& Renderer::settings() const {
  return impl_->settings;
}

std::string Renderer::gl_renderer() const {
  impl_->make_current();
  const auto* name = glGetString(GL_RENDERER);
  return name ? reinterpret_cast<const char*>(name) : "";
}

}  // namespace sph::render

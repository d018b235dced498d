#pragma once
/// \file renderer.hpp
/// Headless OpenGL (OSMesa, llvmpipe) renderer of a particle state: the SPH interpolant of a
/// quantity on the pixel grid, or the particles as discs, with a colour bar and the time.

#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>

#include "render/colormap.hpp"
#include "render/image.hpp"
#include "sph/particles.hpp"

namespace sph::render {

/// Colour of the frame around the field. Empty space inside the field (no particle within
/// 2h) is the colour map's Colormap::empty, which every colour of the map stands out from.
inline constexpr Rgb8 background_rgb{20, 20, 20};
/// Colour of wall particles (ParticleKind::wall), which never add to the field.
inline constexpr Rgb8 wall_rgb{128, 128, 128};

/// What is drawn.
enum class Mode {
  /// The SPH interpolant A(x) = sum_j (m_j/rho_j) A_j W(|x - x_j|, h) / sum_j (m_j/rho_j) W
  /// (Shepard-normalised) at every pixel centre (from sums sampled on a grid up to 4 times
  /// coarser, RenderSettings::field_subsampling); pixels with no particle within 2h are
  /// background.
  field,
  /// Every particle as a disc of area m/rho (radius 0.5 sqrt(m/rho), at least 0.75 px) in
  /// its own colour.
  particles,
};

/// Which per-particle value A_j is drawn.
enum class Quantity {
  density,   ///< rho_j from Particles::density [mass/length^2]
  speed,     ///< |v_j| [length/time]
  pressure,  ///< p_j from Particles::pressure [mass/time^2]
  /// omega_j = dv/dx - du/dy, the SPH curl sph::vorticity() [1/time]: signed, drawn with a
  /// range symmetric about 0 and a diverging map; FrameInput::custom_values when given.
  vorticity,
  dye,     ///< Particles::dye, the scene's dye(x, y) at t = 0, carried by the particle [-]
  id,      ///< Particles::id, the permanent particle number [-]
  custom,  ///< FrameInput::custom_values (tests, derived fields)
};

std::string_view to_string(Mode mode);
std::string_view to_string(Quantity quantity);
/// "field"/"particles"; "density"/"speed"/"pressure"/"vorticity"/"dye"/"id"/"custom";
/// nullopt otherwise.
std::optional<Mode> parse_mode(std::string_view name);
std::optional<Quantity> parse_quantity(std::string_view name);

/// Samples per smoothing length below which RenderSettings::field_subsampling = 0 does not
/// coarsen the field's accumulation grid.
inline constexpr double min_texels_per_h = 4.0;

/// Bounds of RenderSettings::width and height [pixels].
inline constexpr int min_frame_size = 64;
inline constexpr int max_frame_size = 8192;

/// Settings fixed for a whole run.
struct RenderSettings {
  int width = 512;   ///< whole frame [pixels], even (H.264 yuv420p), in [64, 8192]
  int height = 512;  ///< whole frame [pixels], even, in [64, 8192]
  Mode mode = Mode::field;
  Quantity quantity = Quantity::density;
  /// The field mode's sums are accumulated on a grid `field_subsampling` times coarser than
  /// the pixels and resolved at every pixel by bilinear interpolation of both sums (then
  /// Shepard-divided): 1 samples every pixel centre; 0 (the default) takes the coarsest of
  /// 1, 2 and 4 that keeps at least min_texels_per_h samples per smoothing length, where the
  /// interpolant is smooth enough that the difference is below the 8-bit colour step
  /// (tests/renderer_test.cpp measures it). 2 or 4 force that factor.
  int field_subsampling = 0;
  /// Colour map name (see colormap_names()); empty: "coolwarm" (diverging) for density
  /// (centred on rest_density) and vorticity (centred on 0), "viridis" for everything else.
  std::string colormap;
  /// Use [range_min, range_max] (finite, min < max) as the colour range; otherwise it is
  /// chosen automatically from the first frame rendered (auto_color_range) and kept for the
  /// run.
  bool has_range = false;
  double range_min = 0.0;  ///< value at the bottom of the colour map [quantity's unit]
  double range_max = 1.0;  ///< value at the top of the colour map [quantity's unit]
  /// Without has_range: make the automatic range symmetric about range_centre (NaN: the
  /// quantity's own centre, rest_density for density and 0 otherwise). A diverging map and
  /// vorticity always get a symmetric range.
  bool symmetric_range = false;
  double range_centre = std::numeric_limits<double>::quiet_NaN();  ///< [quantity's unit]
  /// Scales of the flow that bound the automatic range from below (0: unknown): the speed U
  /// the flow reaches and the sound speed c(rho0) [length/time] (see auto_color_range).
  double flow_speed = 0.0;
  double sound_speed = 0.0;
  bool draw_colorbar = true;  ///< colour bar with its numeric range beside/below the field
  bool draw_time = true;      ///< "t = 0.500" above the field
  double rest_density = 1.0;  ///< rho0, the centre of a diverging density map [mass/length^2]
  /// Label of the colour bar; empty: the quantity's name ("density", "speed", ...).
  std::string label;
  /// Units printed after the time ("t = 0.500 s") and the bar's label ("speed [m/s]");
  /// empty: none.
  std::string time_unit;
  std::string value_unit;
  /// Velocity arrows over the picture, one per cell of a coarse grid (about arrow_cells
  /// across the field's longer side, no cell under 16 pixels), each the mean velocity of the
  /// fluid in its cell, the longest 0.9 cell long. Drawn in white with a dark edge in both modes.
  bool arrows = false;
  int arrow_cells = 24;  ///< cells along the field's longer side, in [4, 256]
  /// Folder of the GLSL files; empty: $SPH_SHADER_DIR, else
  /// <executable dir>/../share/sph2d/shaders, else the source tree's shaders/.
  std::filesystem::path shader_dir;
  /// TrueType font of the labels; empty: $SPH_FONT, else DejaVuSans from fonts-dejavu-core.
  std::filesystem::path font;
};

/// The first problem found with `settings`, as a sentence, or "" if they are good: the
/// frame size (even, in [min_frame_size, max_frame_size]), the mode and quantity (known
/// enumerators), the range (finite ends and span, min < max, when has_range), rest_density
/// (positive, finite), the range centre (NaN or finite), the flow scales (finite, >= 0),
/// arrow_cells, field_subsampling (0, 1, 2 or 4) and the colour map's name (empty or known). Needs
/// no GL context, so a caller can refuse bad settings before it creates anything; Renderer's
/// constructor throws this message as std::invalid_argument.
std::string check_settings(const RenderSettings& settings);

/// One frame's input. The particles are only read during render().
struct FrameInput {
  const sph::Particles* particles = nullptr;  ///< positions in [0, width) x [0, height)
  double width = 1.0;                         ///< box size along x [length]
  double height = 1.0;                        ///< box size along y [length]
  double smoothing_length = 0.026;            ///< h [length]; the kernel's support is 2h
  double time = 0.0;                          ///< simulated time, printed as "t = 0.500"
  /// Particles within 2h of the x edges also splat across them; false: the box is closed
  /// along x, its left and right edges drawn as grey (wall_rgb) bands outside the field.
  bool periodic_x = true;
  bool periodic_y = true;  ///< the same along y (bottom and top edges)
  /// Per-particle values for Quantity::custom (size == particles->size()); else unused.
  std::span<const double> custom_values;
};

/// A rectangle of an Image, (x, y) its top-left pixel [pixels].
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

/// Renders frames of a fixed size and style. Owns an OSMesa core-profile GL 3.3 context
/// (no window system). Not thread-safe; one thread renders. The output is deterministic:
/// the same input gives the same bytes on the same machine and Mesa build (the field's sums
/// are added on the CPU in particle order, and llvmpipe draws the discs of a pixel in
/// submission order whatever its thread count; LP_NUM_THREADS need not be set).
class Renderer {
 public:
  /// Creates the GL context and compiles the shaders. Throws std::invalid_argument for bad
  /// settings (check_settings's message) and
  /// std::runtime_error if OSMesa, a shader or the font cannot be loaded.
  explicit Renderer(const RenderSettings& settings);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  /// Draws one frame of settings().width x settings().height pixels. The first call fixes
  /// the colour range (unless given) and the layout. Throws std::invalid_argument if the
  /// input is malformed (null particles, array sizes, h <= 0, box <= 0).
  Image render(const FrameInput& frame);

  /// The colour range [min, max] in the quantity's unit: from the settings, else from the
  /// first frame's fluid particles (rounded_color_range in color_range.hpp): density with a
  /// diverging map: rho0 -/+ max |rho_j - rho0| (at least 1e-3 rho0); speed: [0, max |v_j|]
  /// (max 1 if all are at rest); otherwise [min, max] of the values (+/- max(1e-3 |A|,
  /// 1e-12) if they are all equal). Chosen ends are rounded outward to two significant
  /// digits of the span (0.00999 -> 0.010). nullopt before the first frame when the settings
  /// give none.
  std::optional<std::pair<double, double>> range() const;

  /// Where the field is drawn in the image: pixel (px, py) of this rectangle shows box
  /// position ((px - x + 0.5) W / width, H - (py - y + 0.5) H / height). nullopt before the
  /// first frame (it depends on the box's aspect ratio and the labels' widths).
  std::optional<PixelRect> field_rect() const;

  const RenderSettings& settings() const;
  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string gl_renderer() const;

  /// The shader folder the renderer uses for these settings (see RenderSettings).
  static std::filesystem::path find_shader_dir(const RenderSettings& settings);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sph::render

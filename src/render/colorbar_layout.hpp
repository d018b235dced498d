#pragma once
/// \file colorbar_layout.hpp
/// Where a frame's parts go (the field, the colour bar beside or below it, the bar's ticks
/// and labels, the time) and drawing all but the field: CPU arithmetic on pixels, no GL
/// (internal to sph_render).

#include <string>
#include <utility>
#include <vector>

#include "render/colormap.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/text.hpp"

namespace sph::render::detail {

/// A labelled position on the colour bar.
struct Tick {
  double t = 0.0;  ///< position along the bar, 0 = range minimum, 1 = maximum
  std::string label;
};

/// The largest `max_interior` colorbar_ticks honours, whatever it is asked for.
inline constexpr int max_interior_ticks = 32;

/// "%#.4g" of v, for the bar's two ends (which need not be round numbers).
std::string format_end(double v);

/// Ticks of the colour bar [lo, hi]: both ends, labelled with their values, and round
/// values between them: the multiples of the finest step of 1, 2, 2.5 or 5 x 10^k that has
/// at most `max_interior` + 2 multiples in [lo, hi] (`max_interior` itself at most
/// max_interior_ticks; 0: no interior ticks, the ends labelled at the step of 1 interior
/// tick), so up to `max_interior` + 2 interior ticks when the ends are not round. Every
/// label shows the same number of decimals. An interior tick closer than `min_gap` (a fraction of
/// the bar) to an end is dropped; a round value at an end replaces the end's label. Bounded for
/// every input: a range that is empty, not finite, narrower than 1e-290 or narrower than 1e-12 of
/// its magnitude (no round step the doubles resolve there) gets its two ends only, labelled with
/// format_end.
std::vector<Tick> colorbar_ticks(double lo, double hi, int max_interior, double min_gap);

/// The frame's parts [pixels].
struct FrameLayout {
  PixelRect field;
  PixelRect bar;  ///< empty when no colour bar
  bool bar_beside = true;
  int font_px = 0;
  std::vector<Tick> ticks;
};

/// The layout of a settings.width x settings.height frame showing a box of aspect ratio
/// `box_aspect` (width / height) with colour range `range`: the bar beside the field when
/// box_aspect <= width / height, else below it (fixed by the shapes, not by the labels, so
/// the same for every quantity of a run). `text` gives the labels' metrics; null
/// when neither the bar nor the time is drawn.
FrameLayout compute_layout(const RenderSettings& settings, const TextRasterizer* text,
                           std::pair<double, double> range, double box_aspect);

/// Draws the field's outline, "t = 0.500", the colour bar of `colormap` with its ticks and
/// labels, and settings.label into `image` (whose field is already drawn).
void draw_decorations(Image& image, const FrameLayout& layout, const RenderSettings& settings,
                      const TextRasterizer* text, const Colormap& colormap, double time);

/// The box's closed edges (those of an axis that is not periodic: the walls hold the fluid
/// there) as wall_rgb bands of `thickness` pixels just outside the field, over its outline.
void draw_closed_edges(Image& image, const PixelRect& field, bool periodic_x, bool periodic_y,
                       int thickness);

}  // namespace sph::render::detail

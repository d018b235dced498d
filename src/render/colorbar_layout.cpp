#include "render/colorbar_layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sph::render::detail {

namespace {

constexpr Rgb8 text_rgb{225, 225, 225};
constexpr Rgb8 outline_rgb{90, 90, 90};

// Round steps are sought only where the doubles resolve them: a span of at least 1e-290
// keeps the steps (>= span / 1000) and the tolerances (1e-9 span) normal numbers, and ends
// within 1e12 spans of zero keep every multiple k of the step below 2^53, so k counts
// exactly. Outside these, [0, 1e-320] or [1e15, 1e15 + 1e-3], the bar shows its two ends.
constexpr double smallest_tick_span = 1e-290;
constexpr double largest_magnitude_per_span = 1e12;

struct TickStep {
  double step = 0.0;  ///< 0: no round values between the ends
  int decimals = 0;   ///< decimals of a label at that step
};

/// The finest of 1, 2, 2.5, 5 x 10^k giving at most max_interior + 2 multiples in [lo, hi].
TickStep round_step(double lo, double hi, int max_interior) {
  const double span = hi - lo;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  TickStep s;
  if (!(span >= smallest_tick_span) || !std::isfinite(span) || max_interior <= 0 ||
      magnitude > largest_magnitude_per_span * span) {
    return s;
  }
  const double base = std::pow(10.0, std::floor(std::log10(span)) - 2.0);
  for (int decade = 0; decade < 6; ++decade) {
    for (double mantissa : {1.0, 2.0, 2.5, 5.0}) {
      const double candidate = mantissa * base * std::pow(10.0, decade);
      const double count = std::floor(hi / candidate) - std::ceil(lo / candidate) + 1.0;
      if (count <= max_interior + 2) {
        s.step = candidate;
        const int exponent = static_cast<int>(std::floor(std::log10(candidate) + 1e-9));
        s.decimals = std::max(0, -exponent + (mantissa == 2.5 ? 1 : 0));  // 0.25: 2, 25: 0
        return s;
      }
    }
  }
  return s;
}

void fill_rect(Image& image, int x, int y, int w, int h, Rgb8 c) {
  const int x0 = std::max(x, 0), y0 = std::max(y, 0);
  const int x1 = std::min(x + w, image.width), y1 = std::min(y + h, image.height);
  for (int py = y0; py < y1; ++py) {
    for (int px = x0; px < x1; ++px) {
      std::uint8_t* p = image.pixel(px, py);
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
  }
}

/// A one-pixel frame just outside the rectangle.
void outline_rect(Image& image, const PixelRect& r, Rgb8 c) {
  fill_rect(image, r.x - 1, r.y - 1, r.width + 2, 1, c);
  fill_rect(image, r.x - 1, r.y + r.height, r.width + 2, 1, c);
  fill_rect(image, r.x - 1, r.y, 1, r.height, c);
  fill_rect(image, r.x + r.width, r.y, 1, r.height, c);
}

/// The largest rectangle of aspect ratio box_aspect within avail_w x avail_h (empty if
/// that is under 8 pixels either way); its position is left to the caller.
PixelRect fit(double box_aspect, int avail_w, int avail_h) {
  PixelRect r;
  if (avail_w < 8 || avail_h < 8) return r;
  double w = std::min<double>(avail_w, avail_h * box_aspect);
  double h = w / box_aspect;
  if (h > avail_h) {
    h = avail_h;
    w = h * box_aspect;
  }
  r.width = std::max(1, static_cast<int>(std::floor(w)));
  r.height = std::max(1, static_cast<int>(std::floor(h)));
  return r;
}

/// Sizes shared by both placements of the bar [pixels].
struct Spacing {
  int margin = 0;         ///< around the field and the bar
  int top = 0;            ///< strip above the field for the time and the bar's name
  int bar_thickness = 0;  ///< across the bar
  int tick_len = 0;
  int line = 0;  ///< a label's line height
};

/// Beside: field | gap | bar | tick | labels | margin. At most one label per 2.5 lines.
FrameLayout layout_beside(const FrameLayout& base, const Spacing& s, const TextRasterizer& text,
                          int W, int H, double box_aspect, std::pair<double, double> range) {
  FrameLayout side = base;
  side.bar_beside = true;
  const int side_avail_h = H - s.top - s.margin;
  const int side_labels = std::clamp(side_avail_h * 2 / (5 * s.line) - 2, 0, 8);
  side.ticks = colorbar_ticks(range.first, range.second, side_labels,
                              1.2 * s.line / std::max(side_avail_h, 1));
  int label_w = 0;
  for (const auto& tick : side.ticks)
    label_w = std::max(label_w, text.width(tick.label));
  const int panel_w = s.margin + s.bar_thickness + s.tick_len + 3 + label_w + s.margin;
  side.field = fit(box_aspect, W - s.margin - panel_w, side_avail_h);
  const int group_w = side.field.width + panel_w;
  side.field.x = std::max(s.margin, (W - group_w) / 2);
  side.field.y = s.top + (side_avail_h - side.field.height) / 2;
  side.bar = {side.field.x + side.field.width + s.margin, side.field.y, s.bar_thickness,
              side.field.height};
  return side;
}

/// Below: field / gap / bar / tick / labels / margin. Labels need their width plus a gap.
FrameLayout layout_below(const FrameLayout& base, const Spacing& s, const TextRasterizer& text,
                         int W, int H, double box_aspect, std::pair<double, double> range) {
  const auto [lo, hi] = range;
  FrameLayout below = base;
  below.bar_beside = false;
  const int panel_h = s.margin + s.bar_thickness + s.tick_len + s.line + s.margin;
  below.field = fit(box_aspect, W - 2 * s.margin, H - s.top - panel_h);
  below.field.x = (W - below.field.width) / 2;
  below.field.y = s.top + (H - s.top - panel_h - below.field.height) / 2;
  below.bar = {below.field.x, below.field.y + below.field.height + s.margin, below.field.width,
               s.bar_thickness};
  // As many labels as fit side by side with a gap of two lines: measured on the labels
  // themselves (round values can carry more decimals than the ends).
  const int width = std::max(below.field.width, 1);
  for (int labels = 6; labels >= 0; --labels) {
    int widest = std::max(text.width(format_end(lo)), text.width(format_end(hi)));
    below.ticks = colorbar_ticks(lo, hi, labels, 0.0);
    for (const auto& tick : below.ticks)
      widest = std::max(widest, text.width(tick.label));
    const int slot = widest + 2 * s.line;
    if (static_cast<int>(below.ticks.size()) * slot > width && labels > 0) continue;
    below.ticks = colorbar_ticks(lo, hi, labels, static_cast<double>(slot) / width);
    break;
  }
  return below;
}

/// The bar's ticks and their labels: beside it to the right, or below it.
void draw_ticks(Image& image, const FrameLayout& l, const TextRasterizer& text, int tick_len) {
  const PixelRect& bar = l.bar;
  for (std::size_t i = 0; i < l.ticks.size(); ++i) {
    const Tick& tick = l.ticks[i];
    if (l.bar_beside) {
      const int y =
          bar.y + bar.height - 1 - static_cast<int>(std::lround(tick.t * (bar.height - 1)));
      fill_rect(image, bar.x + bar.width + 1, y, tick_len, 1, text_rgb);
      const int mid = (text.ascent() - text.descent()) / 2;
      text.draw(image, bar.x + bar.width + 1 + tick_len + 3, y + mid, tick.label, text_rgb);
    } else {
      const int x = bar.x + static_cast<int>(std::lround(tick.t * (bar.width - 1)));
      fill_rect(image, x, bar.y + bar.height + 1, 1, tick_len, text_rgb);
      const int w = text.width(tick.label);
      // End labels align with the bar's ends, interior ones centre on their tick.
      const int left = i == 0 ? bar.x : i + 1 == l.ticks.size() ? bar.x + bar.width - w : x - w / 2;
      text.draw(image, left, bar.y + bar.height + 1 + tick_len + text.ascent(), tick.label,
                text_rgb);
    }
  }
}

}  // namespace

std::string format_end(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%#.4g", v);  // keeps trailing zeros: 1.020
  return buffer;
}

std::vector<Tick> colorbar_ticks(double lo, double hi, int max_interior, double min_gap) {
  max_interior = std::min(max_interior, max_interior_ticks);
  const double span = hi - lo;
  // With no room for interior ticks the step still sets the ends' decimals, so that the two
  // ends show the same precision ("0.990" and "1.010", not "0.9900" and "1.010").
  const bool interior = max_interior > 0;
  const TickStep round = round_step(lo, hi, std::max(max_interior, 1));
  const double step = round.step;
  int decimals = round.decimals;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  const bool scientific = magnitude >= 1e5 || (magnitude > 0.0 && magnitude < 1e-3);
  auto round_label = [&](double v) {
    char buffer[32];
    if (scientific) {
      std::snprintf(buffer, sizeof buffer, "%.3g", v);
    } else {
      std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    }
    return std::string(buffer);
  };
  const double tiny = 1e-9 * std::max(span, 1e-300);
  std::vector<double> interior_values;
  bool lo_round = false, hi_round = false;
  if (step > 0.0) {
    // The whole multiples k of the step in [lo, hi]: at most max_interior + 2 by the step's
    // choice, one more at either end through the tolerances; that count bounds the loop.
    const double first = std::ceil(lo / step - 1e-9);
    for (int i = 0; i < std::max(max_interior, 1) + 6; ++i) {
      const double k = first + i;
      if (!(k * step <= hi + tiny)) break;
      const double v = std::abs(k) < 0.5 ? 0.0 : k * step;
      const double t = (v - lo) / span;
      if (std::abs(v - lo) <= tiny) {
        lo_round = true;
      } else if (std::abs(v - hi) <= tiny) {
        hi_round = true;
      } else if (interior && t >= min_gap && t <= 1.0 - min_gap) {
        interior_values.push_back(v);
      }
    }
  }
  // Ends that are not round values get one more decimal, and so do all labels, so that
  // every label shows the same number of decimals.
  if (step > 0.0 && !(lo_round && hi_round)) ++decimals;
  std::vector<Tick> ticks;
  ticks.push_back({0.0, step > 0.0 ? round_label(lo) : format_end(lo)});
  for (double v : interior_values)
    ticks.push_back({(v - lo) / span, round_label(v)});
  ticks.push_back({1.0, step > 0.0 ? round_label(hi) : format_end(hi)});
  return ticks;
}

FrameLayout compute_layout(const RenderSettings& settings, const TextRasterizer* text,
                           std::pair<double, double> range, double box_aspect) {
  const int W = settings.width, H = settings.height;
  FrameLayout best;
  const int font_px = text ? text->line_height() : 0;
  Spacing s;
  s.margin = std::max(4, text ? (text->ascent() * 3) / 4 : 8);
  best.font_px = font_px;
  // Top strip for "t = ..." and the bar's label.
  s.top = s.margin + (text ? text->line_height() + s.margin / 2 : 0);
  if (!settings.draw_colorbar) {
    best.field = fit(box_aspect, W - 2 * s.margin, H - s.top - s.margin);
    best.field.x = (W - best.field.width) / 2;
    best.field.y = s.top + (H - s.top - s.margin - best.field.height) / 2;
    return best;
  }
  s.bar_thickness = std::max(8, font_px);
  s.tick_len = std::max(3, font_px / 4);
  s.line = text->line_height();
  // The bar's place follows from the shapes alone, never from its labels' widths: beside
  // a box no wider (relative to its height) than the frame, below a wider one.
  const bool beside = box_aspect * H <= static_cast<double>(W);
  return beside ? layout_beside(best, s, *text, W, H, box_aspect, range)
                : layout_below(best, s, *text, W, H, box_aspect, range);
}

void draw_decorations(Image& image, const FrameLayout& l, const RenderSettings& settings,
                      const TextRasterizer* text, const Colormap& colormap, double time) {
  outline_rect(image, l.field, outline_rgb);
  if (!text) return;
  const int baseline = l.field.y - std::max(2, text->ascent() / 3) - text->descent();
  if (settings.draw_time) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "t = %.3f%s%s", time,
                  settings.time_unit.empty() ? "" : " ", settings.time_unit.c_str());
    text->draw(image, l.field.x, baseline, buffer, text_rgb);
  }
  if (!settings.draw_colorbar) return;
  const PixelRect& bar = l.bar;
  const bool beside = l.bar_beside;
  // The bar's colours come from the same table and rounding as the field's.
  const int length = beside ? bar.height : bar.width;
  for (int k = 0; k < length; ++k) {
    const double t = length > 1 ? static_cast<double>(k) / (length - 1) : 0.5;
    const Rgb8 c = colormap.sample_rgb8(t);
    if (beside) {
      fill_rect(image, bar.x, bar.y + bar.height - 1 - k, bar.width, 1, c);
    } else {
      fill_rect(image, bar.x + k, bar.y, 1, bar.height, c);
    }
  }
  outline_rect(image, bar, outline_rgb);
  const int tick_len = std::max(3, l.font_px / 4);
  draw_ticks(image, l, *text, tick_len);
  // The quantity's name above the bar (right-aligned to the frame's used area).
  const int name_w = text->width(settings.label);
  const int right = beside ? bar.x + bar.width + tick_len + 3 + name_w : l.field.x + l.field.width;
  const int name_x = beside ? std::min(bar.x, image.width - name_w - 2) : right - name_w;
  text->draw(image, std::max(0, name_x), baseline, settings.label, text_rgb);
}

void draw_closed_edges(Image& image, const PixelRect& f, bool periodic_x, bool periodic_y,
                       int thickness) {
  const int t = thickness;
  if (!periodic_x) {
    fill_rect(image, f.x - t, f.y - t, t, f.height + 2 * t, wall_rgb);
    fill_rect(image, f.x + f.width, f.y - t, t, f.height + 2 * t, wall_rgb);
  }
  if (!periodic_y) {
    fill_rect(image, f.x - t, f.y - t, f.width + 2 * t, t, wall_rgb);
    fill_rect(image, f.x - t, f.y + f.height, f.width + 2 * t, t, wall_rgb);
  }
}

}  // namespace sph::render::detail

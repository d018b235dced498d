#include "render/arrows.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sph::render::detail {

namespace {

constexpr Rgb8 arrow_rgb{255, 255, 255};
constexpr Rgb8 arrow_edge_rgb{0, 0, 0};

/// A square brush of side `width` at (x, y), clipped to `clip`.
void dot(Image& image, const PixelRect& clip, int x, int y, int width, Rgb8 c) {
  for (int dy = 0; dy < width; ++dy) {
    for (int dx = 0; dx < width; ++dx) {
      const int px = x + dx - width / 2, py = y + dy - width / 2;
      if (px < clip.x || py < clip.y || px >= clip.x + clip.width || py >= clip.y + clip.height)
        continue;
      std::uint8_t* p = image.pixel(px, py);
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
  }
}

/// A line from (x0, y0) to (x1, y1) [pixels], one brush step per pixel of its length.
void line(Image& image, const PixelRect& clip, double x0, double y0, double x1, double y1,
          int width, Rgb8 c) {
  const int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(x1 - x0, y1 - y0))));
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    dot(image, clip, static_cast<int>(std::lround(x0 + t * (x1 - x0))),
        static_cast<int>(std::lround(y0 + t * (y1 - y0))), width, c);
  }
}

}  // namespace

std::vector<Arrow> velocity_arrows(const FrameInput& frame, int cells_long, double& cell) {
  const Particles& p = *frame.particles;
  cell = std::max(frame.width, frame.height) / cells_long;
  const int nx = std::max(1, static_cast<int>(std::lround(frame.width / cell)));
  const int ny = std::max(1, static_cast<int>(std::lround(frame.height / cell)));
  const double cw = frame.width / nx, ch = frame.height / ny;
  std::vector<double> mass(static_cast<std::size_t>(nx) * ny, 0.0), mx(mass), my(mass);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.kind.empty() && p.kind[i] == ParticleKind::wall) continue;
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i])) continue;
    const int cx = std::clamp(static_cast<int>(std::floor(p.x[i] / cw)), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>(std::floor(p.y[i] / ch)), 0, ny - 1);
    const auto c = static_cast<std::size_t>(cy) * nx + static_cast<std::size_t>(cx);
    mass[c] += p.mass[i];
    mx[c] += p.mass[i] * p.vx[i];
    my[c] += p.mass[i] * p.vy[i];
  }
  std::vector<Arrow> arrows;
  for (int cy = 0; cy < ny; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      const auto c = static_cast<std::size_t>(cy) * nx + static_cast<std::size_t>(cx);
      if (!(mass[c] > 0.0)) continue;
      arrows.push_back({(cx + 0.5) * cw, (cy + 0.5) * ch, mx[c] / mass[c], my[c] / mass[c]});
    }
  }
  return arrows;
}

void draw_arrows(Image& image, const PixelRect& field, const FrameInput& frame, int cells_long) {
  // No cell under 16 pixels: smaller arrows would be a texture, not arrows.
  const int longest_px = std::max(field.width, field.height);
  cells_long = std::clamp(longest_px / 16, 4, std::max(cells_long, 4));
  double cell = 0.0;
  const std::vector<Arrow> arrows = velocity_arrows(frame, cells_long, cell);
  double longest = 0.0;
  for (const Arrow& a : arrows)
    longest = std::max(longest, std::hypot(a.vx, a.vy));
  if (!(longest > 0.0) || !std::isfinite(longest)) return;
  const double px_per_x = field.width / frame.width, px_per_y = field.height / frame.height;
  const double scale = 0.9 * cell / longest;  // [length per unit of speed]
  const int edge = std::max(3, field.width / 256 + 2), core = std::max(1, edge - 2);
  for (const int pass : {0, 1}) {  // the dark outline under every arrow first
    const int width = pass == 0 ? edge : core;
    const Rgb8 colour = pass == 0 ? arrow_edge_rgb : arrow_rgb;
    for (const Arrow& a : arrows) {
      // Image rows run downwards: y flips.
      const double dx = a.vx * scale * px_per_x, dy = -a.vy * scale * px_per_y;
      const double length = std::hypot(dx, dy);
      if (length < 1.5) continue;
      const double cx = field.x + a.x * px_per_x, cy = field.y + field.height - a.y * px_per_y;
      const double x0 = cx - 0.5 * dx, y0 = cy - 0.5 * dy, x1 = cx + 0.5 * dx, y1 = cy + 0.5 * dy;
      line(image, field, x0, y0, x1, y1, width, colour);
      // The head: two strokes a third of the length, 30 degrees either side of the shaft.
      const double ux = dx / length, uy = dy / length, head = length / 3.0;
      const double c30 = std::cos(std::numbers::pi / 6.0), s30 = std::sin(std::numbers::pi / 6.0);
      line(image, field, x1, y1, x1 - head * (c30 * ux - s30 * uy),
           y1 - head * (s30 * ux + c30 * uy), width, colour);
      line(image, field, x1, y1, x1 - head * (c30 * ux + s30 * uy),
           y1 - head * (-s30 * ux + c30 * uy), width, colour);
    }
  }
}

}  // namespace sph::render::detail

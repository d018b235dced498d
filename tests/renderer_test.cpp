#include "render/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>

#include "render/arrows.hpp"
#include "render/image_diff.hpp"
#include "render/png_io.hpp"
#include "render_lattice.hpp"

namespace sph::render {
namespace {

using testing::Lattice;
using testing::square_lattice;
using testing::test_output;

FrameInput input_of(const Lattice& l, std::span<const double> custom = {}, bool periodic = true) {
  FrameInput f;
  f.particles = &l.particles;
  f.width = l.width;
  f.height = l.height;
  f.smoothing_length = l.smoothing_length;
  f.time = 0.0;
  f.periodic_x = periodic;
  f.periodic_y = periodic;
  f.custom_values = custom;
  return f;
}

/// The field's pixels only, as an image of their own.
Image crop(const Image& image, const PixelRect& r) {
  Image out(r.width, r.height);
  for (int y = 0; y < r.height; ++y) {
    std::copy_n(image.pixel(r.x, r.y + y), 3 * r.width, out.pixel(0, y));
  }
  return out;
}

int max_channel_difference(const std::uint8_t* p, const Rgb8& c) {
  int d = 0;
  for (int k = 0; k < 3; ++k)
    d = std::max(d, std::abs(int{p[k]} - int{c[static_cast<size_t>(k)]}));
  return d;
}

std::size_t distinct_colours(const Image& image) {
  std::set<std::uint32_t> colours;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    colours.insert(std::uint32_t{image.rgb[i]} << 16 | std::uint32_t{image.rgb[i + 1]} << 8 |
                   image.rgb[i + 2]);
  }
  return colours.size();
}

/// Custom values over the colour range [0, 1], the field alone (no colour bar, no time).
RenderSettings bare_custom_settings() {
  RenderSettings s;
  s.quantity = Quantity::custom;
  s.has_range = true;
  s.range_min = 0.0;
  s.range_max = 1.0;
  s.draw_colorbar = false;
  s.draw_time = false;
  return s;
}

// Oracle: A_j = x_j on a uniform lattice. Away from the open x edges (farther than 2h, so
// every kernel is complete) the Shepard interpolant of a linear field on a symmetric lattice
// equals x to within 1e-3 of the box (measured error < 1e-4, it is second order in dx/h), so
// each pixel must show colormap(x / W), x its centre: at most 2 units of 255 per channel
// (1 for float rounding at the 8-bit boundary, 1 for the interpolation error).
TEST(Renderer, LinearFieldIsTheColormapGradient) {
  const Lattice l = square_lattice(64, 64);
  std::vector<double> a(l.particles.x);
  RenderSettings s;
  s.width = 384;
  s.height = 320;
  s.quantity = Quantity::custom;
  s.colormap = "viridis";
  s.has_range = true;
  s.range_min = 0.0;
  s.range_max = 1.0;
  Renderer r(s);
  FrameInput f = input_of(l, a);
  f.periodic_x = false;  // A = x jumps at a periodic x edge; keep y periodic
  const Image image = r.render(f);
  write_png(test_output("linear_gradient.png"), image);
  const PixelRect rect = *r.field_rect();
  ASSERT_GT(rect.width, 200);
  const Colormap& map = find_colormap("viridis");
  int worst = 0, checked = 0;
  for (int px = 0; px < rect.width; ++px) {
    const double x = (px + 0.5) * l.width / rect.width;
    if (x < 2.0 * l.smoothing_length + l.dx || x > l.width - 2.0 * l.smoothing_length - l.dx) {
      continue;
    }
    const Rgb8 expected = map.sample_rgb8(x / l.width);
    for (int py = 0; py < rect.height; ++py) {
      worst =
          std::max(worst, max_channel_difference(image.pixel(rect.x + px, rect.y + py), expected));
      ++checked;
    }
  }
  EXPECT_GT(checked, 150 * rect.height);
  EXPECT_LE(worst, 2);
  RecordProperty("worst_channel_error", worst);
  // A varying field must not come out blank or flat.
  EXPECT_GT(distinct_colours(crop(image, rect)), 150u);
}

// The field is the SPH interpolant sum_j V_j A_j W / sum_j V_j W with each particle's own
// volume V_j = m_j / rho_j (Monaghan 1992 section 2.1, Shepard-normalised). Two fluids side
// by side on one lattice (rho = 1 for x < 1/2, 3 beyond, masses rho dx^2: equal volumes),
// A = 0 in the light one and 1 in the heavy one: each pixel of every 16th row, sums at every
// pixel centre, must show the map's colour of that interpolant, evaluated here in double
// precision, within 2 units of 255 per channel (float sums, the 8-bit boundary; measured 0),
// farther than 2h + dx from the open x edges. At the interface it is 1/2 by the mirror
// symmetry of equal volumes; weighing by mass, 3/4 (viridis's colours at 1/2 and 3/4 differ
// by 59 units in the red channel).
TEST(Renderer, FieldOfTwoFluidsIsTheVolumeWeightedInterpolant) {
  Lattice l = square_lattice(32, 32);
  Particles& p = l.particles;
  std::vector<double> a(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.density[i] = p.x[i] < 0.5 ? 1.0 : 3.0;
    p.mass[i] = p.density[i] * l.dx * l.dx;
    a[i] = p.x[i] < 0.5 ? 0.0 : 1.0;
  }
  RenderSettings s = bare_custom_settings();
  s.width = 256;
  s.height = 256;
  s.colormap = "viridis";
  s.field_subsampling = 1;
  Renderer r(s);
  FrameInput f = input_of(l, a);
  f.periodic_x = false;  // the step is not periodic; keep y periodic
  const Image image = r.render(f);
  const PixelRect rect = *r.field_rect();
  const double h = l.smoothing_length;
  // Monaghan's cubic spline (METHOD.md "Kernel"), sigma = 10 / (7 pi) / h^2.
  auto kernel = [h](double dist) {
    const double q = dist / h, t = std::max(2.0 - q, 0.0);
    const double shape = q <= 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q : 0.25 * t * t * t;
    return 10.0 / (7.0 * std::numbers::pi) / (h * h) * shape;
  };
  auto interpolant = [&](double x, double y) {
    double sum_a = 0.0, sum_w = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      const double dy = std::remainder(y - p.y[j], l.height);  // periodic y
      const double w = p.mass[j] / p.density[j] * kernel(std::hypot(x - p.x[j], dy));
      sum_a += w * a[j];
      sum_w += w;
    }
    return sum_a / sum_w;
  };
  ASSERT_NEAR(interpolant(0.5, 0.5 * l.dx), 0.5, 1e-12);
  const Colormap& map = find_colormap("viridis");
  int worst = 0, checked = 0;
  for (int py = 0; py < rect.height; py += 16) {
    const double y = l.height - (py + 0.5) * l.height / rect.height;
    for (int px = 0; px < rect.width; ++px) {
      const double x = (px + 0.5) * l.width / rect.width;
      if (x < 2.0 * h + l.dx || x > l.width - 2.0 * h - l.dx) continue;
      const Rgb8 expected = map.sample_rgb8(interpolant(x, y));
      worst =
          std::max(worst, max_channel_difference(image.pixel(rect.x + px, rect.y + py), expected));
      ++checked;
    }
  }
  EXPECT_GT(checked, 150 * rect.height / 16);
  EXPECT_LE(worst, 2);
  RecordProperty("worst_channel_error", worst);
}

// A uniform state is one flat colour everywhere, periodic edges included; with the default
// diverging map and the range chosen about rho0, that colour is the map's centre.
// (40 x 40 particles in 256 px: point sprites; 6 x 6 in 512 px: 2h = 200 px, quads.)
TEST(Renderer, UniformDensityIsOneFlatColour) {
  for (const auto& [n, size] : {std::pair{40, 256}, std::pair{6, 512}}) {
    SCOPED_TRACE(n);
    const double rho0 = 1000.0;
    const Lattice l = square_lattice(n, n, 1.0, 1.0, rho0);
    RenderSettings s;
    s.width = size;
    s.height = size;
    s.rest_density = rho0;
    Renderer r(s);
    const Image image = r.render(input_of(l));
    write_png(test_output("uniform_density_" + std::to_string(n) + ".png"), image);
    const auto range = *r.range();
    EXPECT_DOUBLE_EQ(range.first, rho0 - 1.0);
    EXPECT_DOUBLE_EQ(range.second, rho0 + 1.0);
    const Rgb8 centre = find_colormap("coolwarm").sample_rgb8(0.5);
    const Image field = crop(image, *r.field_rect());
    int worst = 0;
    for (int y = 0; y < field.height; ++y) {
      for (int x = 0; x < field.width; ++x) {
        worst = std::max(worst, max_channel_difference(field.pixel(x, y), centre));
      }
    }
    EXPECT_LE(worst, 1);
    RecordProperty("worst_channel_error", worst);
  }
}

// Seams: a periodic box has no edges, so translating every particle (with wrap-around) by a
// whole number of pixels must translate the picture by exactly that, wrapped. Random values
// per particle make any missing or doubled ghost splat near an edge show. Tolerance: 2 units
// per channel (single-precision positions change in the last bits when shifted).
void expect_no_seams(int nx, int ny, int frame_width, int frame_height, const std::string& name) {
  SCOPED_TRACE(name);
  Lattice l = square_lattice(nx, ny, 1.0, 0.75);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> a(l.particles.size());
  for (double& v : a)
    v = uniform(rng);
  RenderSettings s = bare_custom_settings();
  s.width = frame_width;
  s.height = frame_height;
  auto render_shifted = [&](bool periodic) {
    Renderer r(s);
    const Image first = r.render(input_of(l, a, periodic));
    const PixelRect rect = *r.field_rect();
    const Image before = crop(first, rect);
    const int kx = rect.width / 2, ky = rect.height / 3;
    Lattice moved = l;
    for (std::size_t i = 0; i < moved.particles.size(); ++i) {
      moved.particles.x[i] = std::fmod(l.particles.x[i] + kx * l.width / rect.width, l.width);
      moved.particles.y[i] = std::fmod(l.particles.y[i] + ky * l.height / rect.height, l.height);
    }
    const Image after = crop(r.render(input_of(moved, a, periodic)), rect);
    // Unshift: pixel (px, py) of `before` is pixel (px + kx, py - ky) of `after` (rows down).
    Image unshifted(after.width, after.height);
    for (int y = 0; y < after.height; ++y) {
      for (int x = 0; x < after.width; ++x) {
        const int sx = (x + kx) % after.width;
        const int sy = (y - ky + after.height) % after.height;
        std::copy_n(after.pixel(sx, sy), 3, unshifted.pixel(x, y));
      }
    }
    return std::pair{before, unshifted};
  };
  const auto [before, after] = render_shifted(true);
  const double max_diff = image_metric(before, after, Metric::max);
  if (max_diff > 2.0) {
    write_png(test_output(name + "_before.png"), before);
    write_png(test_output(name + "_after_unshifted.png"), after);
    write_png(test_output(name + "_diff.png"), difference_image(before, after));
  }
  ::testing::Test::RecordProperty(name + "_max_channel_difference", std::to_string(max_diff));
  EXPECT_LE(max_diff, 2.0) << "diff image in " << test_output(name + "_diff.png");
  EXPECT_GT(distinct_colours(before), 40u);
  // Control: without ghost copies the same comparison must fail, or the test proves nothing.
  const auto [open_before, open_after] = render_shifted(false);
  EXPECT_GT(image_metric(open_before, open_after, Metric::max), 20.0);
}

// 2h = 16 px: splats are point sprites.
TEST(Renderer, PeriodicBoxHasNoSeams) {
  expect_no_seams(48, 36, 320, 256, "seams");
}

// 2h = 160 px: sprites would exceed llvmpipe's 255 px points, so splats are quads.
TEST(Renderer, PeriodicBoxHasNoSeamsWithLargeSplats) {
  expect_no_seams(8, 6, 512, 400, "seams_coarse");
}

TEST(Renderer, SameInputGivesSameBytes) {
  Lattice l = square_lattice(50, 50);
  for (std::size_t i = 0; i < l.particles.size(); ++i) {
    l.particles.density[i] =
        1.0 + 0.01 * std::sin(6.0 * l.particles.x[i]) * std::cos(4.0 * l.particles.y[i]);
    l.particles.vx[i] = std::sin(3.0 * l.particles.y[i]);
  }
  for (Mode mode : {Mode::field, Mode::particles}) {
    RenderSettings s;
    s.mode = mode;
    s.quantity = Quantity::speed;
    Renderer first(s);
    const Image a = first.render(input_of(l));
    const Image b = first.render(input_of(l));
    Renderer second(s);
    const Image c = second.render(input_of(l));
    EXPECT_EQ(a.rgb, b.rgb) << to_string(mode);
    EXPECT_EQ(a.rgb, c.rgb) << to_string(mode);
  }
}

// The colour range is fixed by the first frame, never rescaled: a later, wider state keeps
// it, and the rest of the picture (the labels) stays the same except the time.
TEST(Renderer, RangeIsChosenOnceFromTheFirstFrame) {
  Lattice l = square_lattice(40, 40);
  for (std::size_t i = 0; i < l.particles.size(); ++i) {
    l.particles.density[i] = 1.0 + 0.02 * std::sin(2.0 * std::numbers::pi * l.particles.x[i]);
  }
  RenderSettings s;
  Renderer r(s);
  const Image first = r.render(input_of(l));
  write_png(test_output("density_wave.png"), first);
  const auto range = *r.range();
  // auto: the 1st..99th percentiles widened by 5 % of their span, rounded outward: the wave's
  // +/- 0.02 (to within its sampling) becomes +/- 0.022.
  EXPECT_NEAR(range.first, 0.978, 1e-3);
  EXPECT_NEAR(range.second, 1.022, 1e-3);
  EXPECT_NEAR(range.first + range.second, 2.0, 1e-12);  // symmetric about rho0
  for (double& rho : l.particles.density)
    rho = 1.0 + 3.0 * (rho - 1.0);
  FrameInput later = input_of(l);
  later.time = 0.5;
  const Image second = r.render(later);
  write_png(test_output("density_wave_later.png"), second);
  EXPECT_EQ(*r.range(), range);
  // The frame outside the field changes only where "t = 0.500" is written (above the field).
  const PixelRect rect = *r.field_rect();
  int changed_outside = 0, changed_below_top = 0;
  for (int y = 0; y < first.height; ++y) {
    for (int x = 0; x < first.width; ++x) {
      const bool inside =
          x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height;
      if (inside) continue;
      if (!std::equal(first.pixel(x, y), first.pixel(x, y) + 3, second.pixel(x, y))) {
        ++changed_outside;
        if (y >= rect.y) ++changed_below_top;
      }
    }
  }
  EXPECT_GT(changed_outside, 10);
  EXPECT_EQ(changed_below_top, 0);
}

TEST(Renderer, ColourBarAndTimeAreDrawn) {
  Lattice l = square_lattice(20, 20);
  std::vector<double> a(l.particles.x);
  RenderSettings s;
  s.width = 512;
  s.height = 384;
  s.quantity = Quantity::custom;
  s.colormap = "viridis";
  Renderer r(s);
  const Image with = r.render(input_of(l, a, false));
  s.draw_colorbar = false;
  s.draw_time = false;
  Renderer bare(s);
  const Image without = bare.render(input_of(l, a, false));
  write_png(test_output("colourbar_landscape.png"), with);
  // Both ends of the map appear outside the field (the bar), and text pixels exist.
  const PixelRect rect = *r.field_rect();
  const Colormap& map = find_colormap("viridis");
  bool low = false, high = false;
  int light = 0;
  for (int y = 0; y < with.height; ++y) {
    for (int x = rect.x + rect.width + 1; x < with.width; ++x) {
      const std::uint8_t* p = with.pixel(x, y);
      low = low || max_channel_difference(p, map.sample_rgb8(0.0)) == 0;
      high = high || max_channel_difference(p, map.sample_rgb8(1.0)) == 0;
      if (p[0] > 200 && p[1] > 200 && p[2] > 200) ++light;
    }
  }
  EXPECT_TRUE(low);
  EXPECT_TRUE(high);
  EXPECT_GT(light, 50);
  EXPECT_GT(bare.field_rect()->width, rect.width);  // the bar took room beside the field
}

TEST(Renderer, TallFramePutsTheBarBelow) {
  Lattice l = square_lattice(20, 20);
  RenderSettings s;
  s.width = 256;
  s.height = 384;
  Renderer r(s);
  const Image image = r.render(input_of(l));
  write_png(test_output("colourbar_portrait.png"), image);
  const PixelRect rect = *r.field_rect();
  EXPECT_GT(rect.width, 200);
  EXPECT_LT(rect.y + rect.height, 320);
}

// (4 x 4 in 256 px: point sprites; 2 x 2 in 1024 px: discs of radius ~230 px, drawn as quads
// because sprites that large exceed llvmpipe's 255 px points.)
TEST(Renderer, ParticlesModeDrawsDiscsInTheirColours) {
  for (const auto& [n, size] : {std::pair{4, 256}, std::pair{2, 1024}}) {
    SCOPED_TRACE(n);
    const Lattice l = square_lattice(n, n);
    std::vector<double> a(l.particles.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = static_cast<double>(i) / static_cast<double>(a.size() - 1);
    }
    RenderSettings s;
    s.width = size;
    s.height = size;
    s.mode = Mode::particles;
    s.quantity = Quantity::custom;
    s.colormap = "viridis";
    Renderer r(s);
    const Image image = r.render(input_of(l, a));
    write_png(test_output("particles_mode_" + std::to_string(n) + ".png"), image);
    const PixelRect rect = *r.field_rect();
    const Colormap& map = find_colormap("viridis");
    auto pixel_at = [&](double x, double y) {
      const int px = rect.x + static_cast<int>(x / l.width * rect.width);
      const int py = rect.y + static_cast<int>((1.0 - y / l.height) * rect.height);
      return image.pixel(px, py);
    };
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_LE(max_channel_difference(pixel_at(l.particles.x[i], l.particles.y[i]),
                                       map.sample_rgb8(a[i])),
                1)
          << "particle " << i;
    }
    // The box centre is a cell corner between four discs (n even): the map's empty colour.
    EXPECT_EQ(max_channel_difference(pixel_at(0.5, 0.5), map.empty), 0);
  }
}

// Walls: grey, and never part of the field. Pixels not covered by a wall disc must be exactly
// those of the same fluid without walls, and the chosen range must ignore the walls' values.
TEST(Renderer, WallParticlesAreGreyAndDoNotContribute) {
  const Lattice fluid = square_lattice(32, 32);
  std::vector<double> a(fluid.particles.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    a[i] = std::sin(7.0 * fluid.particles.x[i]);
  Lattice walls = fluid;
  std::vector<double> a_walls = a;
  sph::Particles& p = walls.particles;
  for (int k = 0; k < 8; ++k) {
    p.x.push_back(0.3 + 0.05 * k);
    p.y.push_back(0.5);
    for (auto* v : {&p.vx, &p.vy, &p.ax, &p.ay, &p.pressure, &p.density_rate})
      v->push_back(0.0);
    p.mass.push_back(fluid.particles.mass[0]);
    p.density.push_back(1.0);
    p.id.push_back(static_cast<std::uint32_t>(p.id.size()));
    p.kind.push_back(sph::ParticleKind::wall);
    a_walls.push_back(1e6);
  }
  RenderSettings s;
  s.quantity = Quantity::custom;
  Renderer with_walls(s);
  Renderer without(s);
  const Image image = with_walls.render(input_of(walls, a_walls));
  const Image reference = without.render(input_of(fluid, a));
  write_png(test_output("walls.png"), image);
  EXPECT_EQ(*with_walls.range(), *without.range());
  const PixelRect rect = *with_walls.field_rect();
  int grey = 0, differing = 0;
  for (int y = rect.y; y < rect.y + rect.height; ++y) {
    for (int x = rect.x; x < rect.x + rect.width; ++x) {
      if (max_channel_difference(image.pixel(x, y), wall_rgb) == 0) {
        ++grey;
      } else if (!std::equal(image.pixel(x, y), image.pixel(x, y) + 3, reference.pixel(x, y))) {
        ++differing;
      }
    }
  }
  EXPECT_GT(grey, 8 * 10);
  EXPECT_EQ(differing, 0);
}

// Oracle: the periodic shear u = U sin(2 pi y) has vorticity -2 pi U cos(2 pi y). The frame
// of Quantity::vorticity (computed by the renderer with sph::vorticity) in the range
// +/- 2 pi U must show, on every row, the map's colour of the analytic value: within 6 units
// of 255 per channel (the SPH curl's 2 % error, kernel smoothing of the cosine ~1 %, and the
// map's steepest channel, about 1.3 units per 1/255 of t).
TEST(Renderer, VorticityOfAShearIsTheAnalyticCurl) {
  Lattice l = square_lattice(64, 64);
  const double u0 = 0.5, k = 2.0 * std::numbers::pi;
  for (std::size_t i = 0; i < l.particles.size(); ++i)
    l.particles.vx[i] = u0 * std::sin(k * l.particles.y[i]);
  RenderSettings s;
  s.width = 320;
  s.height = 256;
  s.quantity = Quantity::vorticity;
  s.has_range = true;
  s.range_min = -k * u0;
  s.range_max = k * u0;
  Renderer r(s);
  const Image image = r.render(input_of(l));
  write_png(test_output("vorticity_shear.png"), image);
  EXPECT_EQ(r.settings().colormap, "coolwarm");  // signed: the diverging default
  const PixelRect rect = *r.field_rect();
  const Colormap& map = find_colormap("coolwarm");
  int worst = 0;
  for (int py = 0; py < rect.height; ++py) {
    const double y = (rect.height - py - 0.5) * l.height / rect.height;
    const Rgb8 expected = map.sample_rgb8(0.5 - 0.5 * std::cos(k * y));
    for (int px = 0; px < rect.width; px += 7) {
      worst =
          std::max(worst, max_channel_difference(image.pixel(rect.x + px, rect.y + py), expected));
    }
  }
  EXPECT_LE(worst, 6);
  RecordProperty("worst_channel_error", worst);
  // The automatic range of a signed quantity is symmetric about 0 and holds the peaks.
  RenderSettings automatic = s;
  automatic.has_range = false;
  Renderer a(automatic);
  (void)a.render(input_of(l));
  EXPECT_DOUBLE_EQ(a.range()->first, -a.range()->second);
  EXPECT_GE(a.range()->second, 0.98 * k * u0);
}

// The field's sums sampled 4 (or 2) pixels apart and interpolated bilinearly show the same
// picture as sums at every pixel: the default scene's geometry (h = 2 dx, 512^2, 54^2
// particles, about 17 px per h, so the automatic grid is 4 px) with a Taylor-Green speed
// field, and a worst case, random values per particle (the field varies on the scale of h).
// Measured at 4 px: the smooth field differs by at most 1 unit of 255 per channel (RMS 0.25,
// the 8-bit rounding of values a hair apart), the random one by at most 2 (RMS 0.35);
// bounds max 2 / RMS 0.5 and max 4 / RMS 0.7.
TEST(Renderer, CoarseSumsGiveTheSamePictureAsSumsAtEveryPixel) {
  Lattice l = square_lattice(54, 54, 1.0, 1.0, 1.0, 2.0);
  const double k = 2.0 * std::numbers::pi;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> smooth(l.particles.size()), random(l.particles.size());
  for (std::size_t i = 0; i < l.particles.size(); ++i) {
    const double x = l.particles.x[i], y = l.particles.y[i];
    smooth[i] = std::hypot(std::cos(k * x) * std::sin(k * y), std::sin(k * x) * std::cos(k * y));
    random[i] = uniform(rng);
  }
  struct Case {
    const char* name;
    const std::vector<double>* values;
    double max_bound, rms_bound;
  };
  for (const Case& c : {Case{"smooth", &smooth, 2.0, 0.5}, Case{"random", &random, 4.0, 0.7}}) {
    SCOPED_TRACE(c.name);
    RenderSettings s = bare_custom_settings();
    s.field_subsampling = 1;
    Renderer every_pixel(s);
    const Image exact = every_pixel.render(input_of(l, *c.values));
    Image automatic;
    for (const int scale : {0, 2, 4}) {
      s.field_subsampling = scale;
      Renderer coarse(s);
      const Image image = coarse.render(input_of(l, *c.values));
      const PixelRect rect = *coarse.field_rect();
      const double max_diff = image_metric(crop(exact, rect), crop(image, rect), Metric::max);
      const double rms_diff = image_metric(crop(exact, rect), crop(image, rect), Metric::rmse);
      RecordProperty(std::string(c.name) + "_max_" + std::to_string(scale),
                     std::to_string(max_diff));
      EXPECT_LE(max_diff, c.max_bound) << scale;
      EXPECT_LE(rms_diff, c.rms_bound) << scale;
      RecordProperty(std::string(c.name) + "_rms_" + std::to_string(scale),
                     std::to_string(rms_diff));
      if (scale == 0) automatic = image;
      if (scale == 4) {
        // The automatic grid here is the 4 px one.
        EXPECT_EQ(image_metric(automatic, image, Metric::max), 0.0);
        write_png(test_output(std::string("subsampled_") + c.name + ".png"), image);
        // A picture, not a blank: the coarse grid keeps the field's structure.
        EXPECT_GT(distinct_colours(crop(image, rect)), 100u);
      }
    }
  }
  RenderSettings bad;
  bad.field_subsampling = 3;
  EXPECT_NE(check_settings(bad).find("field_subsampling"), std::string::npos);
}

// Empty space (no particle within 2h) is the map's empty colour, not the frame's.
TEST(Renderer, EmptySpaceHasTheMapsEmptyColour) {
  Lattice l = square_lattice(32, 32);
  sph::Particles& p = l.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    p.x[i] *= 0.5;  // the left half only, twice as dense
  for (double& m : p.mass)
    m *= 0.5;
  RenderSettings s;
  s.quantity = Quantity::speed;
  Renderer r(s);
  const Image image = r.render(input_of(l, {}, false));
  const PixelRect rect = *r.field_rect();
  const Colormap& map = find_colormap("viridis");
  EXPECT_EQ(
      max_channel_difference(image.pixel(rect.x + rect.width * 9 / 10, rect.y + 10), map.empty), 0);
  EXPECT_NE(map.empty, background_rgb);
}

// Arrows: a uniform flow along +x gets white arrow pixels in the field; without the overlay
// (or at rest) there are none. Each cell's arrow is the mean velocity of its particles.
TEST(Renderer, VelocityArrowsAreAnOptionalOverlay) {
  Lattice l = square_lattice(32, 32);
  for (double& u : l.particles.vx)
    u = 1.0;
  RenderSettings s;
  s.quantity = Quantity::speed;
  s.has_range = true;
  s.range_min = 0.0;
  s.range_max = 2.0;
  auto white_in_field = [&](const RenderSettings& settings, const Lattice& lattice) {
    Renderer r(settings);
    const Image image = r.render(input_of(lattice));
    const PixelRect rect = *r.field_rect();
    int white = 0;
    for (int y = rect.y; y < rect.y + rect.height; ++y) {
      for (int x = rect.x; x < rect.x + rect.width; ++x) {
        if (max_channel_difference(image.pixel(x, y), Rgb8{255, 255, 255}) == 0) ++white;
      }
    }
    if (settings.arrows) write_png(test_output("arrows.png"), image);
    return white;
  };
  EXPECT_EQ(white_in_field(s, l), 0);
  s.arrows = true;
  s.arrow_cells = 8;
  EXPECT_GT(white_in_field(s, l), 64 * 10);  // 8 x 8 arrows of tens of pixels each
  Lattice still = square_lattice(32, 32);
  EXPECT_EQ(white_in_field(s, still), 0);
  double cell = 0.0;
  const auto arrows = detail::velocity_arrows(input_of(l), 8, cell);
  ASSERT_EQ(arrows.size(), 64u);
  EXPECT_DOUBLE_EQ(cell, 0.125);
  for (const auto& a : arrows) {
    EXPECT_NEAR(a.vx, 1.0, 1e-12);
    EXPECT_NEAR(a.vy, 0.0, 1e-12);
  }
}

// The closed edges of a box are drawn as grey walls just outside the field; a periodic box
// has none.
TEST(Renderer, ClosedEdgesAreDrawnAsWalls) {
  const Lattice l = square_lattice(20, 20);
  RenderSettings s;
  Renderer closed(s), periodic(s);
  const Image a = closed.render(input_of(l, {}, false));
  const Image b = periodic.render(input_of(l, {}, true));
  const PixelRect f = *closed.field_rect();
  for (const auto& [x, y] :
       {std::pair{f.x - 2, f.y + f.height / 2}, std::pair{f.x + f.width + 1, f.y + f.height / 3},
        std::pair{f.x + f.width / 2, f.y - 2}, std::pair{f.x + f.width / 2, f.y + f.height + 2}}) {
    EXPECT_EQ(max_channel_difference(a.pixel(x, y), wall_rgb), 0) << x << ", " << y;
    EXPECT_NE(max_channel_difference(b.pixel(x, y), wall_rgb), 0) << x << ", " << y;
  }
}

// Units: the time label and the bar's label carry them; the field is the same.
TEST(Renderer, UnitsChangeOnlyTheLabels) {
  Lattice l = square_lattice(20, 20);
  RenderSettings s;
  s.quantity = Quantity::id;
  Renderer plain(s);
  s.time_unit = "s";
  s.value_unit = "kg/m^3";
  Renderer with_units(s);
  const Image a = plain.render(input_of(l));
  const Image b = with_units.render(input_of(l));
  write_png(test_output("units.png"), b);
  EXPECT_EQ(with_units.settings().label, "id [kg/m^3]");
  const PixelRect rect = *plain.field_rect();
  EXPECT_EQ(rect, *with_units.field_rect());
  int changed_field = 0, changed_top = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (std::equal(a.pixel(x, y), a.pixel(x, y) + 3, b.pixel(x, y))) continue;
      const bool inside =
          x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height;
      if (inside) ++changed_field;
      if (y < rect.y) ++changed_top;
    }
  }
  EXPECT_EQ(changed_field, 0);
  EXPECT_GT(changed_top, 20);
}

TEST(Renderer, RejectsBadSettingsAndInput) {
  RenderSettings odd;
  odd.width = 513;
  EXPECT_THROW(Renderer{odd}, std::invalid_argument);
  RenderSettings unknown;
  unknown.colormap = "rainbow";
  EXPECT_THROW(Renderer{unknown}, std::invalid_argument);
  RenderSettings s;
  Renderer r(s);
  EXPECT_THROW(r.render(FrameInput{}), std::invalid_argument);
  Lattice l = square_lattice(4, 4);
  l.particles.density[3] = 0.0;
  EXPECT_THROW(r.render(input_of(l)), std::invalid_argument);
  EXPECT_FALSE(r.range().has_value());
  EXPECT_NE(r.gl_renderer().find("llvmpipe"), std::string::npos) << r.gl_renderer();
}

// check_settings needs no GL context: every problem the constructor refuses is named before
// a context exists (the app calls it before it touches the output folder), and the
// constructor throws that same message.
TEST(Renderer, CheckSettingsNamesEachProblemWithoutAContext) {
  EXPECT_EQ(check_settings(RenderSettings{}), "");
  const auto problem = [](auto change) {
    RenderSettings s;
    change(s);
    return check_settings(s);
  };
  EXPECT_NE(problem([](RenderSettings& s) { s.width = 513; }).find("even"), std::string::npos);
  EXPECT_NE(problem([](RenderSettings& s) { s.height = 62; }).find("[64, 8192]"),
            std::string::npos);
  EXPECT_NE(problem([](RenderSettings& s) { s.width = 8194; }), "");
  EXPECT_NE(problem([](RenderSettings& s) { s.mode = static_cast<Mode>(7); }).find("mode"),
            std::string::npos);
  EXPECT_NE(
      problem([](RenderSettings& s) { s.quantity = static_cast<Quantity>(9); }).find("quantity"),
      std::string::npos);
  EXPECT_NE(problem([](RenderSettings& s) { s.colormap = "rainbow"; }).find("viridis"),
            std::string::npos);  // the known maps are listed
  const double inf = std::numeric_limits<double>::infinity();
  const double max = std::numeric_limits<double>::max();
  for (const auto& [lo, hi] : {std::pair{1.0, 1.0}, std::pair{2.0, 1.0}, std::pair{0.0, inf},
                               std::pair{-max, max}, std::pair{0.0, std::nan("")}}) {
    EXPECT_NE(problem([&](RenderSettings& s) {
                s.has_range = true;
                s.range_min = lo;
                s.range_max = hi;
              }).find("colour range"),
              std::string::npos)
        << lo << " " << hi;
  }
  EXPECT_EQ(problem([](RenderSettings& s) {
              s.has_range = true;
              s.range_min = 0.0;
              s.range_max = 1e-320;  // tiny but finite and ordered: the bar copes
            }),
            "");
  EXPECT_NE(problem([](RenderSettings& s) { s.rest_density = 0.0; }), "");
  RenderSettings bad;
  bad.width = 100;
  bad.height = 66;
  bad.colormap = "rainbow";
  try {
    Renderer r(bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), check_settings(bad));
  }
}

// A colour range far narrower than the doubles resolve ([0, 1e-320]: the tick search once
// spun ~1e12 times) still renders, with a bar labelled at its two ends.
TEST(Renderer, SubnormalColourRangeRenders) {
  const Lattice l = square_lattice(8, 8);
  RenderSettings s;
  s.width = 256;
  s.height = 256;
  s.has_range = true;
  s.range_min = 0.0;
  s.range_max = 1e-320;
  Renderer r(s);
  const Image image = r.render(input_of(l));
  EXPECT_EQ(image.width, 256);
  EXPECT_EQ(*r.range(), (std::pair{0.0, 1e-320}));
}

TEST(Renderer, MissingShadersAreAClearError) {
  RenderSettings s;
  s.shader_dir = "/nonexistent/shaders";
  try {
    Renderer r(s);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/shaders"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sph::render

namespace sph::render {
namespace {

// Shader search order: the settings, then $SPH_SHADER_DIR, then the installed
// <exe>/../share/sph2d/shaders, then the source tree (where the tests find them).
TEST(Renderer, ShaderSearchOrder) {
  RenderSettings s;
  s.shader_dir = "/explicit";
  EXPECT_EQ(Renderer::find_shader_dir(s), "/explicit");
  s.shader_dir.clear();
  ::setenv("SPH_SHADER_DIR", "/from/env", 1);
  EXPECT_EQ(Renderer::find_shader_dir(s), "/from/env");
  ::unsetenv("SPH_SHADER_DIR");
  EXPECT_TRUE(std::filesystem::exists(Renderer::find_shader_dir(s) / "field_resolve.frag"));
}

}  // namespace
}  // namespace sph::render

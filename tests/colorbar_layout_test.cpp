#include "render/colorbar_layout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

// The colour bar's layout and ticks are CPU arithmetic: these tests need no GL context
// (only FreeType, for the labels' widths).

namespace sph::render::detail {
namespace {

/// Digits after the decimal point of a fixed-notation label ("1.020": 3).
int decimals_of(const std::string& label) {
  const auto dot = label.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(label.size() - dot - 1);
}

/// The labels of `ticks`, in order.
std::vector<std::string> labels_of(const std::vector<Tick>& ticks) {
  std::vector<std::string> labels;
  for (const auto& tick : ticks)
    labels.push_back(tick.label);
  return labels;
}

// A density range about rho0 = 1 with at most 8 interior ticks: the finest step of 1, 2, 2.5
// or 5 x 10^k with at most 10 multiples in [0.985, 1.015] is 0.005 (2.5e-3 gives 13); both
// ends are multiples of it, so they are labelled as ticks, with the step's 3 decimals, and
// each tick sits where its value lies on the bar (to 1e-12 of the bar).
TEST(ColorbarTicks, RoundValuesBetweenTheEnds) {
  const auto ticks = colorbar_ticks(0.985, 1.015, 8, 0.05);
  EXPECT_EQ(labels_of(ticks), (std::vector<std::string>{"0.985", "0.990", "0.995", "1.000", "1.005",
                                                        "1.010", "1.015"}));
  EXPECT_EQ(ticks.front().t, 0.0);
  EXPECT_EQ(ticks.back().t, 1.0);
  for (std::size_t i = 1; i + 1 < ticks.size(); ++i) {
    EXPECT_GT(ticks[i].t, ticks[i - 1].t);
    EXPECT_NEAR(ticks[i].t, (std::stod(ticks[i].label) - 0.985) / 0.03, 1e-12);
  }
}

// Ends that are not multiples of the step get one more decimal, and so does every label;
// an interior tick closer than min_gap (5 % of the bar) to an end is dropped.
TEST(ColorbarTicks, EndsOffTheStepAddADecimalToEveryLabel) {
  const auto ticks = colorbar_ticks(0.983, 1.017, 8, 0.05);
  EXPECT_EQ(labels_of(ticks),
            (std::vector<std::string>{"0.9830", "0.9850", "0.9900", "0.9950", "1.0000", "1.0050",
                                      "1.0100", "1.0150", "1.0170"}));
  const auto gap = colorbar_ticks(0.983, 1.017, 8, 0.1);  // 0.985 and 1.015 lie at 5.9 %
  EXPECT_EQ(gap.size(), ticks.size() - 2);
  for (const auto& tick : ticks)
    EXPECT_EQ(decimals_of(tick.label), 4) << tick.label;
}

// Round ends keep the step's decimals: [0, 1] at most 4 interior ticks -> 0, 0.2 .. 0.8, 1.
TEST(ColorbarTicks, RoundEndsAreLabelledAsTicks) {
  EXPECT_EQ(labels_of(colorbar_ticks(0.0, 1.0, 4, 0.05)),
            (std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
}

// At most max_interior + 2 round values lie in [lo, hi] (here the ends are not round, so
// all are interior ticks); asked for 0, none; asked for more than max_interior_ticks, the
// bar holds at most that bound's.
TEST(ColorbarTicks, AtMostTheTicksAskedFor) {
  for (int asked : {0, 1, 2, 5, 8}) {
    const auto ticks = colorbar_ticks(-3.7, 12.9, asked, 0.0);
    EXPECT_LE(ticks.size(), static_cast<std::size_t>(asked) + 4) << asked;
    if (asked == 0) {
      EXPECT_EQ(ticks.size(), 2u);
    }
  }
  const auto many = colorbar_ticks(0.0, 1.0, std::numeric_limits<int>::max(), 0.0);
  EXPECT_LE(many.size(), static_cast<std::size_t>(max_interior_ticks) + 2);
  EXPECT_GT(many.size(), 10u);
}

// Hostile ranges: a subnormal width ([0, 1e-320] spun ~1e12 times before), a width below the
// doubles' resolution at the ends' magnitude (k += 1 stalls at k > 2^53), spans that
// overflow, an empty or reversed range, NaN and infinities. Each gives its two ends only,
// labelled with their values (format_end), and returns at once.
TEST(ColorbarTicks, DegenerateRangesGiveTheirEndsOnly) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double max = std::numeric_limits<double>::max();
  const std::pair<double, double> ranges[] = {{0.0, 1e-320},
                                              {0.0, 1e-300},
                                              {1e15, 1e15 + 0.125},
                                              {1e300, 1e300 * (1 + 1e-15)},
                                              {-max, max},
                                              {1.0, 1.0},
                                              {2.0, 1.0},
                                              {0.0, nan},
                                              {nan, 1.0},
                                              {-inf, inf},
                                              {0.0, inf}};
  for (const auto& [lo, hi] : ranges) {
    SCOPED_TRACE(std::to_string(lo) + " .. " + std::to_string(hi));
    const auto ticks = colorbar_ticks(lo, hi, 8, 0.05);
    ASSERT_EQ(ticks.size(), 2u);
    EXPECT_EQ(ticks[0].t, 0.0);
    EXPECT_EQ(ticks[1].t, 1.0);
    EXPECT_EQ(ticks[0].label, format_end(lo));
    EXPECT_EQ(ticks[1].label, format_end(hi));
  }
}

// Just inside the bounds the round steps stay: a span of 1e-280 and ends 1e11 spans from 0.
TEST(ColorbarTicks, NarrowButResolvableRangesStillGetRoundTicks) {
  EXPECT_GT(colorbar_ticks(0.0, 1e-280, 8, 0.05).size(), 2u);
  EXPECT_GT(colorbar_ticks(1e11, 1e11 + 1.0, 8, 0.05).size(), 2u);
}

TEST(ColorbarTicks, EndLabelsKeepTrailingZeros) {
  EXPECT_EQ(format_end(1.02), "1.020");
  EXPECT_EQ(format_end(-2.5e-7), "-2.500e-07");
}

TextRasterizer labels_font(int px) {
  return TextRasterizer(default_font_path(), px);
}

bool inside(const PixelRect& r, int width, int height) {
  return r.x >= 0 && r.y >= 0 && r.x + r.width <= width && r.y + r.height <= height;
}

bool overlap(const PixelRect& a, const PixelRect& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

// A square box in a landscape frame: the bar goes beside the field, as tall as it, right of
// it, both inside the frame; the field keeps the box's aspect ratio to a pixel.
TEST(FrameLayout, LandscapeFramePutsTheBarBeside) {
  RenderSettings s;
  s.width = 512;
  s.height = 384;
  const TextRasterizer text = labels_font(13);
  const FrameLayout l = compute_layout(s, &text, {0.98, 1.02}, 1.0);
  EXPECT_TRUE(l.bar_beside);
  EXPECT_TRUE(inside(l.field, s.width, s.height));
  EXPECT_TRUE(inside(l.bar, s.width, s.height));
  EXPECT_FALSE(overlap(l.field, l.bar));
  EXPECT_EQ(l.bar.height, l.field.height);
  EXPECT_GT(l.bar.x, l.field.x + l.field.width);
  EXPECT_LE(std::abs(l.field.width - l.field.height), 1);
  EXPECT_GE(l.ticks.size(), 3u);
}

// A tall frame: the bar below the field, as wide as it.
TEST(FrameLayout, PortraitFramePutsTheBarBelow) {
  RenderSettings s;
  s.width = 256;
  s.height = 384;
  const TextRasterizer text = labels_font(10);
  const FrameLayout l = compute_layout(s, &text, {0.0, 1.0}, 1.0);
  EXPECT_FALSE(l.bar_beside);
  EXPECT_TRUE(inside(l.bar, s.width, s.height));
  EXPECT_FALSE(overlap(l.field, l.bar));
  EXPECT_EQ(l.bar.width, l.field.width);
  EXPECT_GT(l.bar.y, l.field.y + l.field.height);
}

// Without bar and text the field takes the frame less an 8-pixel margin, centred, and a
// hostile range changes nothing there (no ticks are computed).
TEST(FrameLayout, WithoutTheBarTheFieldFillsTheFrame) {
  RenderSettings s;
  s.width = 320;
  s.height = 320;
  s.draw_colorbar = false;
  s.draw_time = false;
  const FrameLayout l = compute_layout(s, nullptr, {0.0, 1e-320}, 2.0);
  EXPECT_EQ(l.field.width, 304);
  EXPECT_EQ(l.field.height, 152);
  EXPECT_EQ(l.field.x, 8);
  EXPECT_TRUE(l.ticks.empty());
  EXPECT_EQ(l.bar, PixelRect{});
}

// The bar's place follows from the frame's and the box's shapes only: ranges whose labels
// differ in width (0.5 against -12345.7) put it in the same place, beside a box no wider
// than the frame and below a wider one (it jumped with the labels' width before).
TEST(FrameLayout, BarPlaceDoesNotDependOnTheLabels) {
  const TextRasterizer text = labels_font(13);
  for (const auto& [w, h, aspect, beside] :
       {std::tuple{512, 512, 1.0, true}, std::tuple{512, 512, 1.2, false},
        std::tuple{1000, 500, 2.0, true}, std::tuple{512, 512, 5.0, false},
        std::tuple{256, 384, 0.5, true}}) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    const FrameLayout narrow = compute_layout(s, &text, {0.0, 0.5}, aspect);
    const FrameLayout wide = compute_layout(s, &text, {-12345.7, 98765.4}, aspect);
    EXPECT_EQ(narrow.bar_beside, beside) << w << "x" << h << " aspect " << aspect;
    EXPECT_EQ(wide.bar_beside, beside) << w << "x" << h << " aspect " << aspect;
  }
}

// One precision: with no room for interior ticks the two ends still show the same number of
// decimals ("0.99" and "1.01", not "0.9900" and "1.010").
TEST(ColorbarTicks, EndsShareOnePrecisionWithoutInteriorTicks) {
  for (const auto& [lo, hi] : {std::pair{0.99, 1.01}, std::pair{0.9923, 1.0061},
                               std::pair{-3.7, 12.9}, std::pair{99.8, 100.2}}) {
    const auto ticks = colorbar_ticks(lo, hi, 0, 0.0);
    ASSERT_EQ(ticks.size(), 2u);
    EXPECT_EQ(decimals_of(ticks[0].label), decimals_of(ticks[1].label))
        << ticks[0].label << " " << ticks[1].label;
  }
  EXPECT_EQ(labels_of(colorbar_ticks(0.99, 1.01, 0, 0.0)),
            (std::vector<std::string>{"0.99", "1.01"}));
}

// Below the field the labels never overlap, however many decimals the round values need
// (a 5:1 box with the range 1 -/+ 1e-4: "0.999925" is wider than the ends' "0.9999").
TEST(FrameLayout, LabelsBelowTheBarDoNotOverlap) {
  RenderSettings s;
  s.width = 1000;
  s.height = 300;
  const TextRasterizer text = labels_font(17);
  for (const auto& range :
       {std::pair{0.9999, 1.0001}, std::pair{0.0, 1.0}, std::pair{-12345.7, 98765.4}}) {
    const FrameLayout l = compute_layout(s, &text, range, 5.0);
    ASSERT_FALSE(l.bar_beside);
    ASSERT_GE(l.ticks.size(), 2u);
    for (std::size_t k = 1; k < l.ticks.size(); ++k) {
      const double gap = (l.ticks[k].t - l.ticks[k - 1].t) * l.bar.width;
      const double need = 0.5 * (text.width(l.ticks[k].label) + text.width(l.ticks[k - 1].label));
      EXPECT_GT(gap, need) << l.ticks[k - 1].label << " | " << l.ticks[k].label;
    }
  }
}

}  // namespace
}  // namespace sph::render::detail

#include "render/colormap.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace sph::render {
namespace {

// The tables must be the published ones: spot-check the ends against the hex codes the
// authors publish (viridis #440154 .. #fde725; Moreland's coolwarm (59,76,192) .. (180,4,38)).
TEST(Colormap, ViridisEndsMatchPublishedValues) {
  const Colormap& v = find_colormap("viridis");
  EXPECT_EQ(v.table.size(), 256u);
  EXPECT_FALSE(v.diverging);
  EXPECT_EQ(v.sample_rgb8(0.0), (Rgb8{0x44, 0x01, 0x54}));
  EXPECT_EQ(v.sample_rgb8(1.0), (Rgb8{0xfd, 0xe7, 0x25}));
}

TEST(Colormap, CoolwarmEndsAndGreyCentre) {
  const Colormap& c = find_colormap("coolwarm");
  EXPECT_TRUE(c.diverging);
  EXPECT_EQ(c.sample_rgb8(0.0), (Rgb8{59, 76, 192}));
  EXPECT_EQ(c.sample_rgb8(1.0), (Rgb8{180, 4, 38}));
  // The centre is a neutral light grey: channels within 2 of each other.
  const Rgb8 mid = c.sample_rgb8(0.5);
  EXPECT_LE(std::abs(mid[0] - mid[2]), 2);
  EXPECT_GT(mid[1], 200);
}

// Perceptual order: viridis' lightness rises monotonically; a diverging map's lightness
// peaks at the centre and falls symmetrically (within 3 L* units) to both ends.
TEST(Colormap, ViridisLightnessIsMonotonic) {
  const Colormap& v = find_colormap("viridis");
  for (std::size_t i = 1; i < v.table.size(); ++i) {
    EXPECT_GT(cie_lightness(v.table[i]), cie_lightness(v.table[i - 1])) << "entry " << i;
  }
}

TEST(Colormap, CoolwarmLightnessPeaksInTheMiddle) {
  const Colormap& c = find_colormap("coolwarm");
  for (int i = 1; i <= 127; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_GT(cie_lightness(c.table[k]), cie_lightness(c.table[k - 1])) << "entry " << i;
    EXPECT_GT(cie_lightness(c.table[255 - k]), cie_lightness(c.table[256 - k])) << "entry " << i;
    EXPECT_NEAR(cie_lightness(c.table[k]), cie_lightness(c.table[255 - k]), 3.0);
  }
}

TEST(Colormap, SampleInterpolatesAndClamps) {
  const Colormap& v = find_colormap("viridis");
  // t = 0.5 lies half-way between entries 127 and 128.
  const auto c = v.sample(0.5);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(c[i], 0.5f * (v.table[127][i] + v.table[128][i]), 1e-6f);
  }
  EXPECT_EQ(v.sample_rgb8(-1.0), v.sample_rgb8(0.0));
  EXPECT_EQ(v.sample_rgb8(2.0), v.sample_rgb8(1.0));
}

TEST(Colormap, UnknownNameThrowsListingKnownOnes) {
  try {
    find_colormap("jet");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos);
  }
  EXPECT_EQ(colormap_names().size(), 7u);
}

// The sequential maps rise in lightness from end to end (within 0.5 L* between neighbouring
// entries: the tables are uniform in CAM02-UCS, not exactly in CIE L*), by at least 60 L*.
TEST(Colormap, SequentialMapsRiseInLightness) {
  for (const char* name : {"viridis", "cividis", "inferno", "magma", "plasma"}) {
    const Colormap& m = find_colormap(name);
    EXPECT_FALSE(m.diverging) << name;
    ASSERT_EQ(m.table.size(), 256u) << name;
    for (std::size_t i = 1; i < m.table.size(); ++i) {
      EXPECT_GT(cie_lightness(m.table[i]), cie_lightness(m.table[i - 1]) - 0.5) << name << " " << i;
    }
    EXPECT_GT(cie_lightness(m.table[255]) - cie_lightness(m.table[0]), 60.0) << name;
  }
}

// RdBu (ColorBrewer): red (low) through near white to blue (high), lightest in the middle.
TEST(Colormap, RdBuIsDivergingRedToBlue) {
  const Colormap& m = find_colormap("RdBu");
  EXPECT_TRUE(m.diverging);
  const Rgb8 low = m.sample_rgb8(0.0), mid = m.sample_rgb8(0.5), high = m.sample_rgb8(1.0);
  EXPECT_GT(low[0], low[2]);
  EXPECT_GT(high[2], high[0]);
  EXPECT_GT(cie_lightness(m.sample(0.5)), 90.0);
  EXPECT_GT(cie_lightness(m.sample(0.5)), cie_lightness(m.sample(0.0)) + 50.0);
  EXPECT_GT(cie_lightness(m.sample(0.5)), cie_lightness(m.sample(1.0)) + 50.0);
  EXPECT_LE(std::abs(mid[0] - mid[2]), 4);
}

// Every colour of every map stands out from the empty space it is drawn beside: Delta E76
// of at least 35 (the nearest entry: cividis' light end, RdBu's dark ends). viridis' dark end
// on the old #141414 background was 44 in Delta E but 8.6 in L*: its empty space is light.
TEST(Colormap, EveryColourIsVisibleAgainstTheEmptySpace) {
  for (const auto name : colormap_names()) {
    const Colormap& m = find_colormap(name);
    EXPECT_GE(min_delta_e(m, m.empty), 35.0) << name;
    for (const Rgb8 candidate : empty_candidates)
      EXPECT_GE(min_delta_e(m, m.empty), min_delta_e(m, candidate)) << name;
  }
  EXPECT_NE(find_colormap("viridis").empty, (Rgb8{20, 20, 20}));
  EXPECT_NEAR(delta_e({1.0f, 1.0f, 1.0f}, {0.0f, 0.0f, 0.0f}), 100.0, 0.01);
}

}  // namespace
}  // namespace sph::render

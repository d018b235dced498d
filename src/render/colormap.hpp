#pragma once
/// \file colormap.hpp
/// Perceptually uniform colour maps, tabulated at 256 entries from their published
/// definitions, and the one interpolation rule the shaders and the tests share.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace sph::render {

/// An 8-bit sRGB colour.
using Rgb8 = std::array<std::uint8_t, 3>;

/// A colour map: 256 sRGB entries in [0, 1] at t = i / 255, linearly interpolated between.
struct Colormap {
  std::string_view name;                        ///< "viridis", "coolwarm"
  bool diverging = false;                       ///< centred on a reference value (coolwarm)
  std::span<const std::array<float, 3>> table;  ///< 256 entries, sRGB in [0, 1]
  /// Colour of empty space in the field (no particle within 2h): of the neutral greys
  /// empty_candidates, the one farthest (CIE76 Delta E) from the nearest entry of the table,
  /// so that no value vanishes into it (viridis' dark end on a dark background did).
  Rgb8 empty{20, 20, 20};

  /// The colour at t in [0, 1] (clamped): table entries k and k+1 around s = t * 255, mixed
  /// linearly in single precision, exactly as shaders/field_resolve.frag does.
  std::array<float, 3> sample(double t) const;
  /// sample(t) rounded to 8 bits as the GL framebuffer stores it: round(255 c).
  Rgb8 sample_rgb8(double t) const;
};

/// The neutral greys a map's empty-space colour is chosen from: dark, light grey, near white.
inline constexpr std::array<Rgb8, 3> empty_candidates{
    {{20, 20, 20}, {176, 176, 176}, {235, 235, 235}}};

/// CIE76 colour difference Delta E*_ab of two sRGB colours in [0, 1] (D65).
double delta_e(const std::array<float, 3>& a, const std::array<float, 3>& b);

/// The smallest delta_e between `colour` (8-bit) and any entry of `map`'s table.
double min_delta_e(const Colormap& map, Rgb8 colour);

/// The colour map named `name`; throws std::invalid_argument naming the known maps.
const Colormap& find_colormap(std::string_view name);

/// The names find_colormap knows, in a fixed order.
std::vector<std::string_view> colormap_names();

/// CIE L* (D65) of an sRGB colour in [0, 1]: the lightness the tests use to check that a
/// map is perceptually ordered (monotonic for viridis, peaked in the middle for coolwarm).
double cie_lightness(const std::array<float, 3>& srgb);

}  // namespace sph::render

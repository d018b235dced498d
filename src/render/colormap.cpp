#include "render/colormap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "render/colormap_data.hpp"

namespace sph::render {

namespace {

/// sRGB component in [0, 1] to linear light (IEC 61966-2-1).
double linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

/// CIE 1976 L*a*b* (D65 white) of an sRGB colour in [0, 1].
std::array<double, 3> cie_lab(const std::array<float, 3>& srgb) {
  const double r = linear(srgb[0]), g = linear(srgb[1]), b = linear(srgb[2]);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  auto f = [](double t) {
    return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0;
  };
  return {116.0 * f(y) - 16.0, 500.0 * (f(x) - f(y)), 200.0 * (f(y) - f(z))};
}

std::array<float, 3> unit_rgb(Rgb8 c) {
  return {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
}

/// A map with its empty-space colour: the candidate farthest from its nearest table entry.
Colormap make_map(std::string_view name, bool diverging, std::span<const std::array<float, 3>> t) {
  Colormap map{name, diverging, t};
  double best = -1.0;
  for (const Rgb8 candidate : empty_candidates) {
    const double d = min_delta_e(map, candidate);
    if (d > best) {
      best = d;
      map.empty = candidate;
    }
  }
  return map;
}

const std::array<Colormap, 7>& all_colormaps() {
  static const std::array<Colormap, 7> maps = {{
      make_map("viridis", false, detail::viridis_table),
      make_map("cividis", false, detail::cividis_table),
      make_map("inferno", false, detail::inferno_table),
      make_map("magma", false, detail::magma_table),
      make_map("plasma", false, detail::plasma_table),
      make_map("coolwarm", true, detail::coolwarm_table),
      make_map("RdBu", true, detail::rdbu_table),
  }};
  return maps;
}

}  // namespace

std::array<float, 3> Colormap::sample(double t) const {
  const int last = static_cast<int>(table.size()) - 1;
  const float s = std::clamp(static_cast<float>(t), 0.0f, 1.0f) * static_cast<float>(last);
  const int k = std::min(static_cast<int>(std::floor(s)), last - 1);
  const float f = s - static_cast<float>(k);
  std::array<float, 3> c{};
  for (int i = 0; i < 3; ++i) {
    const float a = table[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
    const float b = table[static_cast<std::size_t>(k + 1)][static_cast<std::size_t>(i)];
    c[static_cast<std::size_t>(i)] = a + f * (b - a);
  }
  return c;
}

Rgb8 Colormap::sample_rgb8(double t) const {
  const auto c = sample(t);
  Rgb8 out{};
  for (std::size_t i = 0; i < 3; ++i) {
    out[i] = static_cast<std::uint8_t>(std::lround(std::clamp(c[i], 0.0f, 1.0f) * 255.0f));
  }
  return out;
}

const Colormap& find_colormap(std::string_view name) {
  for (const auto& map : all_colormaps()) {
    if (map.name == name) return map;
  }
  std::string known;
  for (const auto& map : all_colormaps()) {
    known += (known.empty() ? "" : ", ") + std::string(map.name);
  }
  throw std::invalid_argument("unknown colour map '" + std::string(name) + "' (known: " + known +
                              ")");
}

std::vector<std::string_view> colormap_names() {
  std::vector<std::string_view> names;
  for (const auto& map : all_colormaps())
    names.push_back(map.name);
  return names;
}

double cie_lightness(const std::array<float, 3>& srgb) {
  // sRGB (IEC 61966-2-1) to linear, then relative luminance Y, then CIE 1976 L*.
  const double y = 0.2126 * linear(srgb[0]) + 0.7152 * linear(srgb[1]) + 0.0722 * linear(srgb[2]);
  const double eps = 216.0 / 24389.0;
  const double kappa = 24389.0 / 27.0;
  return y > eps ? 116.0 * std::cbrt(y) - 16.0 : kappa * y;
}

double delta_e(const std::array<float, 3>& a, const std::array<float, 3>& b) {
  const auto p = cie_lab(a), q = cie_lab(b);
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                   (p[2] - q[2]) * (p[2] - q[2]));
}

double min_delta_e(const Colormap& map, Rgb8 colour) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& entry : map.table)
    d = std::min(d, delta_e(entry, unit_rgb(colour)));
  return d;
}

}  // namespace sph::render

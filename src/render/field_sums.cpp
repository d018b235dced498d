#include "render/field_sums.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace sph::render::detail {

const std::vector<float>& FieldSums::accumulate(std::span<const float> splats, double h,
                                                const SampleGrid& grid) {
  const auto w = static_cast<std::size_t>(std::max(grid.width, 0));
  const auto rows = static_cast<std::size_t>(std::max(grid.height, 0));
  value_.assign(w * rows, 0.0f);
  weight_.assign(w * rows, 0.0f);
  const float inv_h = static_cast<float>(1.0 / h);
  // W = sigma / h^2 f(q) (METHOD.md "Kernel").
  const float norm = static_cast<float>(10.0 / (7.0 * 3.14159265358979323846) / (h * h));
  const double support = 2.0 * h;
  x_.resize(w);
  for (std::size_t i = 0; i < w; ++i)
    x_[i] = static_cast<float>(grid.x0 + static_cast<double>(i) * grid.step_x);
  const float* xs = x_.data();
  for (std::size_t k = 0; k + 3 < splats.size(); k += 4) {
    const float px = splats[k], py = splats[k + 1], a = splats[k + 2], v = splats[k + 3];
    // The points within 2h of the splat along each axis, clamped to the grid.
    const double fx0 = std::ceil((px - support - grid.x0) / grid.step_x);
    const double fx1 = std::floor((px + support - grid.x0) / grid.step_x);
    const double fy0 = std::ceil((py - support - grid.y0) / grid.step_y);
    const double fy1 = std::floor((py + support - grid.y0) / grid.step_y);
    if (!(fx1 >= 0.0 && fy1 >= 0.0 && fx0 < static_cast<double>(w) &&
          fy0 < static_cast<double>(rows))) {
      continue;  // entirely off the grid (or NaN)
    }
    const auto i0 = static_cast<std::size_t>(std::max(fx0, 0.0));
    const auto i1 = static_cast<std::size_t>(std::min(fx1, static_cast<double>(w) - 1.0));
    const auto j0 = static_cast<std::size_t>(std::max(fy0, 0.0));
    const auto j1 = static_cast<std::size_t>(std::min(fy1, static_cast<double>(rows) - 1.0));
    const float vn = v * norm;  // V sigma / h^2, as the GL splats had it
    for (std::size_t j = j0; j <= j1; ++j) {
      const float dy = static_cast<float>(grid.y0 + static_cast<double>(j) * grid.step_y) - py;
      float* vs = value_.data() + j * w;
      float* ws = weight_.data() + j * w;
      for (std::size_t i = i0; i <= i1; ++i) {
        const float dx = xs[i] - px;
        const float q = std::sqrt(dx * dx + dy * dy) * inv_h;
        // Both branches of f(q) evaluated and one selected, (2 - q) clamped at 0 for q >= 2:
        // no control flow, so the loop vectorises.
        const float t = std::max(2.0f - q, 0.0f);
        const float inner = 1.0f - 1.5f * q * q + 0.75f * q * q * q;
        const float outer = 0.25f * t * t * t;
        const float f = q <= 1.0f ? inner : outer;
        const float wk = vn * f;
        vs[i] += wk * a;
        ws[i] += wk;
      }
    }
  }
  interleaved_.resize(2 * w * rows);
  for (std::size_t p = 0; p < w * rows; ++p) {
    interleaved_[2 * p] = value_[p];
    interleaved_[2 * p + 1] = weight_[p];
  }
  return interleaved_;
}

}  // namespace sph::render::detail

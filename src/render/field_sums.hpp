#pragma once
/// \file field_sums.hpp
/// The field mode's sums, sum_j V_j A_j W(|x - x_j|, h) and sum_j V_j W, on a grid of
/// sample points, computed on the CPU (the renderer uploads them as a texture and resolves
/// them per pixel on the GPU). A loop over each particle's support costs a fraction of what
/// llvmpipe takes to rasterise, shade and blend the same splats as fragments
/// (bench/render_bench BM_DefaultSceneFrame; docs/performance/notes.md "Frames").

#include <span>
#include <vector>

namespace sph::render::detail {

/// A grid of width x height sample points: point (i, j) at (x0 + i step_x, y0 + j step_y)
/// [length], row j = 0 at the bottom (the order of GL texture rows).
struct SampleGrid {
  int width = 0, height = 0;
  double x0 = 0.0, y0 = 0.0;
  double step_x = 1.0, step_y = 1.0;
};

/// The sums on a grid, with buffers kept from one frame to the next.
class FieldSums {
 public:
  /// The sums at every grid point, as interleaved pairs (sum V A W, sum V W) per point, row
  /// by row from the bottom (2 width height floats, valid until the next call). `splats`
  /// holds (x, y, A, V) quadruples [length, length, A's unit, length^2]. W is Monaghan's 2-D
  /// cubic spline (METHOD.md "Kernel"), sigma = 10 / (7 pi), support 2h, evaluated in
  /// single precision like the GL splats it replaced. Each point's sums add the splats in
  /// their order in `splats`, so the result depends on nothing but the input.
  const std::vector<float>& accumulate(std::span<const float> splats, double h,
                                       const SampleGrid& grid);

 private:
  // Planar while adding (the row loop then vectorises), interleaved at the end.
  std::vector<float> value_, weight_, x_, interleaved_;
};

}  // namespace sph::render::detail

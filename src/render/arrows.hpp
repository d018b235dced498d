#pragma once
/// \file arrows.hpp
/// The velocity-arrow overlay: the fluid's mean velocity on a coarse grid of cells, drawn
/// as arrows into a rendered frame (CPU, no GL; internal to sph_render).

#include <vector>

#include "render/image.hpp"
#include "render/renderer.hpp"

namespace sph::render::detail {

/// One arrow: its cell's centre and the mean velocity there.
struct Arrow {
  double x = 0.0, y = 0.0;    ///< cell centre [length]
  double vx = 0.0, vy = 0.0;  ///< [length/time]
};

/// The grid's arrows: cells of side max(W, H) / cells_long (the box's longer side split in
/// `cells_long`, the shorter in as many whole cells of that side, at least one), each
/// with the mass-weighted mean velocity sum m_j v_j / sum m_j of the fluid particles in it;
/// cells without fluid get none. Returns the cell side through `cell` [length].
std::vector<Arrow> velocity_arrows(const FrameInput& frame, int cells_long, double& cell);

/// Draws the arrows into the field rectangle `field` of `image`, on cells no smaller than 16
/// pixels (fewer than `cells_long` where the field is small): the longest one 0.9 cell
/// long (shorter ones in proportion; none shorter than 1.5 pixels), white with a dark
/// outline, each with a head of a third of its length.
void draw_arrows(Image& image, const PixelRect& field, const FrameInput& frame, int cells_long);

}  // namespace sph::render::detail

#include "walls.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "neighbor_grid.hpp"

namespace sph {

namespace {

/// Points from (x0, y0) to (x1, y1), `count` intervals, both ends included.
void add_line(std::vector<WallPoint>& out, double x0, double y0, double x1, double y1, long count) {
  for (long k = 0; k <= count; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(count);
    out.push_back({x0 + t * (x1 - x0), y0 + t * (y1 - y0)});
  }
}

/// `count` points at the midpoints of `count` equal intervals from (x0, y0) to (x1, y1).
void add_edge(std::vector<WallPoint>& out, double x0, double y0, double x1, double y1, long count) {
  for (long k = 0; k < count; ++k) {
    const double t = (static_cast<double>(k) + 0.5) / static_cast<double>(count);
    out.push_back({x0 + t * (x1 - x0), y0 + t * (y1 - y0)});
  }
}

long intervals(double length, double spacing) {
  return std::max(1L, std::lround(length / spacing));
}

/// Wraps along periodic axes; throws for a point outside a closed axis.
WallPoint into_box(WallPoint p, const Domain& d) {
  auto axis = [](double& v, double length, bool periodic, const char* name) {
    if (periodic) {
      v = wrap_periodic(v, length);
    } else if (v < 0.0 || v > length) {
      throw std::invalid_argument(std::string("wall point at ") + name + " = " + std::to_string(v) +
                                  " lies outside the box [0, " + std::to_string(length) + "]");
    }
  };
  axis(p[0], d.width, d.periodic_x, "x");
  axis(p[1], d.height, d.periodic_y, "y");
  return p;
}

}  // namespace

std::vector<WallPoint> wall_points(const Domain& d, const WallLayout& layout,
                                   const FillFunction& region) {
  const double ds = layout.spacing;
  if (!(ds > 0.0)) throw std::invalid_argument("wall spacing must be positive");
  if ((layout.left || layout.right) && d.periodic_x) {
    throw std::invalid_argument("a wall along x = 0 or x = width needs a closed x axis");
  }
  if ((layout.bottom || layout.top) && d.periodic_y) {
    throw std::invalid_argument("a wall along y = 0 or y = height needs a closed y axis");
  }
  std::vector<WallPoint> raw;
  // Box edges: the midpoints of round(L / spacing) equal intervals, so that along a
  // periodic direction they tile the period, and a fluid lattice column (at (i + 1/2) dx
  // on a periodic axis, i dx on a closed one) sits between two wall particles when the
  // spacing is dx / n: in a valley of the wall's corrugated potential. Over a wall
  // particle it would sit on a ridge, and a row pressed down by the fluid's weight slides
  // off it sideways (the lateral instability of a layered fluid on a particle wall).
  const long nx = intervals(d.width, ds), ny = intervals(d.height, ds);
  if (layout.bottom) add_edge(raw, 0.0, 0.0, d.width, 0.0, nx);
  if (layout.top) add_edge(raw, 0.0, d.height, d.width, d.height, nx);
  if (layout.left) add_edge(raw, 0.0, 0.0, 0.0, d.height, ny);
  if (layout.right) add_edge(raw, d.width, 0.0, d.width, d.height, ny);
  for (const WallSegment& s : layout.segments) {
    add_line(raw, s.x0, s.y0, s.x1, s.y1, intervals(std::hypot(s.x1 - s.x0, s.y1 - s.y0), ds));
  }
  if (region) {
    // Outline of the region on a square lattice of spacing ~ds: sites inside with a
    // 4-neighbour outside. Beyond a closed edge counts as inside (no fluid can be there).
    const long cx = intervals(d.width, ds), cy = intervals(d.height, ds);
    const double sx = d.width / cx, sy = d.height / cy;
    auto inside = [&](long i, long j) {
      if (i < 0 || i >= cx) {
        if (!d.periodic_x) return true;
        i = (i + cx) % cx;
      }
      if (j < 0 || j >= cy) {
        if (!d.periodic_y) return true;
        j = (j + cy) % cy;
      }
      return region((static_cast<double>(i) + 0.5) * sx, (static_cast<double>(j) + 0.5) * sy);
    };
    for (long j = 0; j < cy; ++j) {
      for (long i = 0; i < cx; ++i) {
        if (!inside(i, j)) continue;
        if (!inside(i - 1, j) || !inside(i + 1, j) || !inside(i, j - 1) || !inside(i, j + 1)) {
          raw.push_back({(static_cast<double>(i) + 0.5) * sx, (static_cast<double>(j) + 0.5) * sy});
        }
      }
    }
  }
  // Shared corners and overlapping segments would double the force there.
  const double quantum = ds * 1e-3;
  std::set<std::pair<std::int64_t, std::int64_t>> seen;
  std::vector<WallPoint> points;
  points.reserve(raw.size());
  for (const WallPoint& r : raw) {
    const WallPoint p = into_box(r, d);
    const auto key = std::pair{static_cast<std::int64_t>(std::llround(p[0] / quantum)),
                               static_cast<std::int64_t>(std::llround(p[1] / quantum))};
    bool duplicate = false;
    for (std::int64_t a = -1; a <= 1 && !duplicate; ++a) {
      for (std::int64_t b = -1; b <= 1 && !duplicate; ++b) {
        duplicate = seen.count({key.first + a, key.second + b}) > 0;
      }
    }
    if (duplicate) continue;
    seen.insert(key);
    points.push_back(p);
  }
  return points;
}

std::vector<WallPoint> generalised_wall_points(const Domain& d, const WallLayout& layout,
                                               const LatticeLayout& lattice, int layers) {
  if (layers < 1) throw std::invalid_argument("generalised walls need at least one layer");
  if ((layout.left || layout.right) && d.periodic_x) {
    throw std::invalid_argument("a wall along x = 0 or x = width needs a closed x axis");
  }
  if ((layout.bottom || layout.top) && d.periodic_y) {
    throw std::invalid_argument("a wall along y = 0 or y = height needs a closed y axis");
  }
  if (!layout.segments.empty()) {
    throw std::invalid_argument(
        "generalised walls lie along the box's edges only, not on segments");
  }
  const long lx = layers, ly = layers;
  const long columns = lattice.columns, rows = lattice.rows;
  const long i0 = layout.left ? -lx : 0, i1 = columns + (layout.right ? lx : 0);
  const long j0 = layout.bottom ? -ly : 0, j1 = rows + (layout.top ? ly : 0);
  std::vector<WallPoint> points;
  for (long j = j0; j < j1; ++j) {
    for (long i = i0; i < i1; ++i) {
      if (i >= 0 && i < columns && j >= 0 && j < rows) continue;  // the fluid's own sites
      points.push_back({(static_cast<double>(i) + 0.5) * lattice.step_x,
                        (static_cast<double>(j) + 0.5) * lattice.step_y});
    }
  }
  return points;
}

WallSide wall_side(const Domain& d, double x, double y) {
  if (y < 0.0) return WallSide::bottom;
  if (y > d.height) return WallSide::top;
  if (x < 0.0) return WallSide::left;
  if (x > d.width) return WallSide::right;
  // Inside the box (not where generalised_wall_points() lays them): the nearest closed edge.
  std::array<std::pair<double, WallSide>, 4> edges{};
  std::size_t count = 0;
  if (!d.periodic_y) {
    edges[count++] = {y, WallSide::bottom};
    edges[count++] = {d.height - y, WallSide::top};
  }
  if (!d.periodic_x) {
    edges[count++] = {x, WallSide::left};
    edges[count++] = {d.width - x, WallSide::right};
  }
  if (count == 0) return WallSide::bottom;
  return std::min_element(edges.begin(), edges.begin() + static_cast<std::ptrdiff_t>(count),
                          [](const auto& a, const auto& b) { return a.first < b.first; })
      ->second;
}

std::array<double, 2> wall_velocity(const Domain& d, const WallParams& walls, double x, double y) {
  const WallSide side = wall_side(d, x, y);
  const double speed = walls.side_speed[static_cast<std::size_t>(side)];
  if (side == WallSide::bottom || side == WallSide::top) return {speed, 0.0};
  return {0.0, speed};
}

FillFunction clear_of_walls(FillFunction fill, const Domain& domain,
                            const std::vector<WallPoint>& walls, double cutoff,
                            const FillFunction& region) {
  struct Index {
    std::vector<double> x, y;
    std::unique_ptr<NeighborGrid> grid;
    double cutoff2;
  };
  auto index = std::make_shared<Index>();
  index->cutoff2 = cutoff * cutoff;
  for (const WallPoint& p : walls) {
    index->x.push_back(p[0]);
    index->y.push_back(p[1]);
  }
  if (!walls.empty()) {
    index->grid = std::make_unique<NeighborGrid>(domain, cutoff, 1);
    index->grid->build(index->x.data(), index->y.data(), walls.size());
  }
  return [fill = std::move(fill), region, index](double x, double y) {
    if (!fill(x, y)) return false;
    if (region && region(x, y)) return false;
    if (!index->grid) return true;
    bool near = false;
    index->grid->for_each_candidate(static_cast<std::uint32_t>(index->grid->cell_of(x, y)),
                                    [&](std::uint32_t j, double sx, double sy) {
                                      const double dx = (x - index->x[j]) - sx,
                                                   dy = (y - index->y[j]) - sy;
                                      near = near || dx * dx + dy * dy < index->cutoff2;
                                    });
    return !near;
  };
}

void append_walls(Particles& p, const std::vector<WallPoint>& walls, double mass,
                  double rest_density) {
  const std::size_t first = p.size();
  p.resize(first + walls.size());
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const std::size_t i = first + k;
    p.x[i] = walls[k][0];
    p.y[i] = walls[k][1];
    p.mass[i] = mass;
    p.density[i] = rest_density;
    p.id[i] = static_cast<std::uint32_t>(i);
    p.kind[i] = ParticleKind::wall;
  }
}

}  // namespace sph

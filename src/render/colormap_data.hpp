#pragma once
/// \file colormap_data.hpp
/// The tabulated colour maps (generated, see scripts/gen-colormaps.py). Internal.

#include <array>

namespace sph::render::detail {

using Rgb = std::array<float, 3>;

extern const std::array<Rgb, 256> viridis_table;   ///< van der Walt & Smith (2015)
extern const std::array<Rgb, 256> cividis_table;   ///< Nunez, Anderton & Renslow (2018)
extern const std::array<Rgb, 256> inferno_table;   ///< van der Walt & Smith (2015)
extern const std::array<Rgb, 256> magma_table;     ///< van der Walt & Smith (2015)
extern const std::array<Rgb, 256> plasma_table;    ///< van der Walt & Smith (2015)
extern const std::array<Rgb, 256> coolwarm_table;  ///< Moreland (2009), diverging
extern const std::array<Rgb, 256> rdbu_table;      ///< Brewer (ColorBrewer RdBu), diverging

}  // namespace sph::render::detail

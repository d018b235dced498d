#pragma once
/// \file png_io.hpp
/// 8-bit RGB PNG files through libpng.

#include <filesystem>

#include "render/image.hpp"

namespace sph::render {

/// zlib level of write_png: 1 = fastest .. 9 = smallest. Frames are written unfiltered
/// (PNG filter "none"): 8-bit colour-mapped fields repeat byte patterns that deflate finds
/// directly, and on 1024^2 frames "none" at level 6 was both the smallest and among the
/// fastest of the filter/level pairs tried (bench/render_bench measures them).
inline constexpr int default_png_compression = 6;

/// Writes `image` as an 8-bit RGB PNG. The bytes go to a temporary file in the same folder
/// (`.<name>.tmp-<pid>-<n>`) that is renamed onto `path` once complete, so a reader never
/// sees a partial frame; on failure the temporary file is removed. Deterministic: the same
/// image gives the same bytes (no time chunk). Throws std::runtime_error on any I/O error.
void write_png(const std::filesystem::path& path, const Image& image,
               int compression_level = default_png_compression);

/// Reads a PNG (any bit depth or colour type, converted to 8-bit RGB; alpha is composited
/// on black). Throws std::runtime_error if the file is missing or not a valid PNG.
Image read_png(const std::filesystem::path& path);

}  // namespace sph::render

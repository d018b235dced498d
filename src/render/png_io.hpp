#pragma once
/// \file png_io.hpp
/// 8-bit RGB PNG files through libpng.

#include <filesystem>

#include "render/image.hpp"

namespace sph::render {

/// zlib level of write_png: 1 = fastest .. 9 = smallest. Frames are written with the PNG
/// filter "up" (each row less the row above) at level 1. On a default-scene 512^2 speed
/// frame (bench/png-cost.py, AMD EPYC): 4.8 ms and 143 KiB, against 10.9 ms and 114 KiB
/// for "none" at level 6 (the earlier choice) and 4.2 ms and 165 KiB for "none" at level 1;
/// "up" and "sub" at level 6 are the smallest (100 KiB) but take 28-31 ms. The encoder runs
/// beside the simulation, so its CPU time is what a frame costs the run.
inline constexpr int default_png_compression = 1;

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

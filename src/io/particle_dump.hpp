#pragma once
/// \file particle_dump.hpp
/// DIR/particles/particles_NNNNNN.csv (NNNNNN = step): x,y,vx,vy,density,pressure (the
/// `dumped` fields of sph::kParticleFields, in its order), one row per fluid particle in
/// the order of its permanent id.

#include <cstdint>
#include <filesystem>

#include "sph/particles.hpp"

namespace sph::io {

/// The dump's path for `step` under the run folder `dir`.
std::filesystem::path particle_dump_path(const std::filesystem::path& dir, std::int64_t step);

/// Writes the dump atomically (temporary name, then rename). Throws IoError.
void write_particle_dump(const std::filesystem::path& path, const Particles& particles);

}  // namespace sph::io

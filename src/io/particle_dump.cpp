#include "particle_dump.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "io_error.hpp"

namespace sph::io {

std::filesystem::path particle_dump_path(const std::filesystem::path& dir, std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "particles_%06lld.csv", static_cast<long long>(step));
  return dir / "particles" / name;
}

void write_particle_dump(const std::filesystem::path& path, const Particles& p) {
  std::error_code error;
  std::filesystem::create_directories(path.parent_path(), error);
  if (error) throw IoError(path.parent_path(), "cannot create folder: " + error.message());
  // Rows in id order, so dumps of one run line up whatever the memory order. Written in
  // chunks, so a dump of a million particles needs no copy of its text in memory.
  std::vector<std::uint32_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    by_id[p.id[i]] = static_cast<std::uint32_t>(i);
  AtomicFile file(path);
  std::string text = "x,y,vx,vy,density,pressure\n";
  constexpr std::size_t kChunk = 1 << 16;
  text.reserve(kChunk + 256);
  char line[256];
  for (const std::uint32_t i : by_id) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.x[i], p.y[i],
                  p.vx[i], p.vy[i], p.density[i], p.pressure[i]);
    text += line;
    if (text.size() >= kChunk) {
      file.append(text);
      text.clear();
    }
  }
  file.append(text);
  file.commit();
}

}  // namespace sph::io

#include "particle_dump.hpp"

#include <charconv>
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
  // std::to_chars: the shortest text that reads back to the same double (an exact round
  // trip, like %.17g, several times faster).
  char line[256];
  for (const std::uint32_t i : by_id) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    char* out = line;
    for (const double v : {p.x[i], p.y[i], p.vx[i], p.vy[i], p.density[i], p.pressure[i]}) {
      const auto [next, status] = std::to_chars(out, line + sizeof line - 1, v);
      if (status != std::errc()) throw IoError(path, "row does not fit the row buffer");
      out = next;
      *out++ = ',';
    }
    out[-1] = '\n';
    text.append(line, static_cast<std::size_t>(out - line));
    if (text.size() >= kChunk) {
      file.append(text);
      text.clear();
    }
  }
  file.append(text);
  file.commit();
}

}  // namespace sph::io

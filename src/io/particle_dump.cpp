#include "particle_dump.hpp"

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include "io_error.hpp"
#include "run_folder.hpp"

namespace sph::io {

std::filesystem::path particle_dump_path(const std::filesystem::path& dir, std::int64_t step) {
  char name[64];
  std::snprintf(name, sizeof name, "particles_%06lld.csv", static_cast<long long>(step));
  return dir / "particles" / name;
}

void write_particle_dump(const std::filesystem::path& path, const Particles& p) {
  make_run_subfolder(path.parent_path());  // never through a link planted in the folder
  // Rows in id order, so dumps of one run line up whatever the memory order. Written in
  // chunks, so a dump of a million particles needs no copy of its text in memory.
  std::vector<std::uint32_t> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    by_id[p.id[i]] = static_cast<std::uint32_t>(i);
  // The columns: the dumped fields of kParticleFields, in its order.
  std::vector<const double*> columns;
  std::string text;
  for_each_particle_field([&](const auto& field) {
    if constexpr (std::is_same_v<typename std::decay_t<decltype(field)>::Element, double>) {
      if (!field.dumped) return;
      columns.push_back((p.*field.member).data());
      text.append(text.empty() ? "" : ",").append(field.name);
    }
  });
  text.append("\n");
  AtomicFile file(path);
  constexpr std::size_t kChunk = 1 << 16;
  text.reserve(kChunk + 256);
  // std::to_chars: the shortest text that reads back to the same double (an exact round
  // trip, like %.17g, several times faster).
  char line[256];
  for (const std::uint32_t i : by_id) {
    if (p.kind[i] != ParticleKind::fluid) continue;
    char* out = line;
    for (const double* column : columns) {
      const auto [next, status] = std::to_chars(out, line + sizeof line - 1, column[i]);
      if (status != std::errc()) throw IoError(path, "row does not fit the row buffer");
      out = next;
      *out++ = ',';
    }
    line[std::max<std::ptrdiff_t>(out - line, 1) - 1] = '\n';  // over the last comma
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

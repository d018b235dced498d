#include "diagnostics_csv.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io_error.hpp"
#include "run_folder.hpp"

namespace sph::io {

namespace {

std::string errno_text(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

}  // namespace

DiagnosticsCsv::DiagnosticsCsv(const std::filesystem::path& path) : path_(path) {
  // O_EXCL: never overwrite an existing file, never write through a link.
  fd_ = create_new_file(path);
  append(std::string(kHeader) + "," + kTrailingColumns + "\n");
}

DiagnosticsCsv::DiagnosticsCsv(const std::filesystem::path& path, std::int64_t keep_rows,
                               std::int64_t last_step)
    : path_(path) {
  // Written in place: a plain file of this run's only (not a link, FIFO or a hard link
  // that shares its bytes with a file elsewhere).
  fd_ = open_plain_file(path, O_RDWR, "the run's CSV to continue it");
  // The header and `keep_rows` complete rows must be there; what lies after them is cut
  // below, so no more is read than they can take (a row is at most kMaxRowBytes, as
  // write() builds it): a planted file of any length costs no more memory than that.
  if (keep_rows < 0 || keep_rows > (std::int64_t{1} << 40)) {
    throw InputError(
        path, "the checkpoint's row count " + std::to_string(keep_rows) + " is out of range");
  }
  const std::size_t limit = std::strlen(kHeader) + std::strlen(kTrailingColumns) + 2 +
                            static_cast<std::size_t>(keep_rows) * kMaxRowBytes;
  std::string text;
  char buffer[1 << 16];
  while (text.size() < limit) {
    const ssize_t got = ::read(fd_, buffer, std::min(sizeof buffer, limit - text.size()));
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw IoError(path, errno_text("read failed"));
    if (got == 0) break;
    text.append(buffer, static_cast<std::size_t>(got));
  }
  std::size_t end = text.find('\n');
  if (end == std::string::npos) throw InputError(path, "no header line");
  std::size_t row_start = 0;
  for (std::int64_t row = 0; row < keep_rows; ++row) {
    row_start = end + 1;
    end = text.find('\n', row_start);
    if (end == std::string::npos) {
      throw InputError(path, "has " + std::to_string(row) + " complete rows, the checkpoint " +
                                 std::to_string(keep_rows) + "; not the run it belongs to");
    }
  }
  if (keep_rows > 0) {
    char* after = nullptr;
    const long long step = std::strtoll(text.c_str() + row_start, &after, 10);
    if (after == text.c_str() + row_start || *after != ',' || step != last_step) {
      throw InputError(path, "row " + std::to_string(keep_rows) + " is not step " +
                                 std::to_string(last_step) +
                                 " as the checkpoint says; not the run it belongs to");
    }
  }
  rows_ = keep_rows;
  bytes_ = static_cast<off_t>(end + 1);
  // Rows after the checkpoint (the run went on past it) are dropped: they are recomputed.
  if (::ftruncate(fd_, bytes_) != 0 || ::lseek(fd_, bytes_, SEEK_SET) < 0) {
    throw IoError(path, errno_text("cannot truncate"));
  }
}

DiagnosticsCsv::~DiagnosticsCsv() {
  if (fd_ >= 0) ::close(fd_);
}

void DiagnosticsCsv::append(const std::string& text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t written = ::write(fd_, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) {
      const std::string why = errno_text("write failed");
      // Cut the partial row, so the file holds only complete rows.
      if (::ftruncate(fd_, bytes_) == 0) ::lseek(fd_, bytes_, SEEK_SET);
      throw IoError(path_, why);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  bytes_ += static_cast<off_t>(text.size());
}

void DiagnosticsCsv::write(const Diagnostics& d) {
  // std::to_chars: the shortest text that reads back to the same double (exact round trip,
  // like %.17g, but several times faster; a row is written at every step).
  char row[kMaxRowBytes];
  char* out = row;
  char* const end = row + sizeof row;
  auto put = [&](auto value) {
    const auto [next, error] = std::to_chars(out, end - 1, value);
    if (error != std::errc()) throw IoError(path_, "row does not fit the row buffer");
    out = next;
    *out++ = ',';
  };
  put(d.step);
  for (const double v :
       {d.time, d.dt, d.kinetic_energy, d.internal_energy, d.dissipated_energy, d.total_energy,
        d.momentum_x, d.momentum_y, d.density_min, d.density_max, d.density_mean, d.max_speed}) {
    put(v);
  }
  put(d.dt_force_violations);
  put(d.wall_energy);
  put(d.gravity_energy);
  out[-1] = '\n';
  append(std::string(row, static_cast<std::size_t>(out - row)));
  ++rows_;
}

}  // namespace sph::io

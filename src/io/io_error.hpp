#pragma once
/// \file io_error.hpp
/// The output library's errors: a file could not be created or written (IoError), or input
/// to continue from is unusable (InputError).

#include <filesystem>
#include <stdexcept>
#include <string>

namespace sph::io {

class IoError : public std::runtime_error {
 public:
  IoError(const std::filesystem::path& path, const std::string& what)
      : std::runtime_error(path.string() + ": " + what) {}
};

/// Input the output library was asked to continue from is unusable: a truncated, corrupt or
/// other-version checkpoint, or a run folder that does not match it. Nothing was changed.
class InputError : public std::runtime_error {
 public:
  InputError(const std::filesystem::path& path, const std::string& what)
      : std::runtime_error(path.string() + ": " + what) {}
};

/// Writes `text` to `path` through a temporary name in the same folder, then renames it,
/// so that a reader never sees a half-written file under the final name. With `durable`,
/// the file is fsync'ed before the rename and the folder after it, so the new file
/// survives a crash of the machine. On failure (disk full, ...) the temporary is removed,
/// any earlier file under `path` is left as it was, and IoError says why (errno text).
void write_file_atomically(const std::filesystem::path& path, const std::string& text,
                           bool durable = false);

/// The streaming form of write_file_atomically, for files too large to hold in memory:
/// append() writes through to the temporary, commit() renames it into place (fsync'ed
/// first with `durable`). Destroyed without commit() (an error, an exception), it removes
/// the temporary and leaves any earlier file under `path` as it was.
class AtomicFile {
 public:
  explicit AtomicFile(const std::filesystem::path& path, bool durable = false);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void append(const char* data, std::size_t size);
  void append(const std::string& text) { append(text.data(), text.size()); }
  void commit();

 private:
  [[noreturn]] void fail(const char* what);
  std::filesystem::path path_, temporary_;
  int fd_ = -1;
  bool durable_ = false;
};

}  // namespace sph::io

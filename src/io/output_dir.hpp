#pragma once
/// \file output_dir.hpp
/// The run's output folder: created fresh, or reused only when the user says --force; held
/// by one run at a time (flock(2) on DIR/.sph-render.lock); and the names a run may write,
/// or remove, directly inside it.

#include <filesystem>
#include <string>
#include <vector>

namespace sph::io {

/// The lock file's name inside the output folder; it holds the locking process's pid.
inline constexpr const char* kLockFileName = ".sph-render.lock";

/// An exclusive flock(2) on DIR/.sph-render.lock, held until destroyed (or the process
/// ends: the kernel drops it with the descriptor, so a killed run leaves no stale lock).
/// The file holds the pid while the lock is held and is left empty when it is released,
/// so a finished run's folder has the same bytes whichever process wrote it.
class OutputLock {
 public:
  OutputLock() = default;
  /// Locks `dir` (which must exist), creating the lock file, and writes this pid into it.
  /// Throws InputError naming the other process's pid if another run holds it, IoError if
  /// the file cannot be created.
  explicit OutputLock(const std::filesystem::path& dir);
  ~OutputLock();
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  bool held() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// Throws InputError naming the holder's pid if another process holds `dir`'s lock;
/// changes nothing (a folder without a lock file is free).
void check_output_dir_free(const std::filesystem::path& dir);

/// Creates `dir` (and its parents) and locks it. If it is held by another run, throws
/// InputError and changes nothing. If it exists and is not empty (the lock file aside),
/// throws IoError unless `force`. Whatever lies in it under a name a run writes must be a
/// plain file or folder of its own (check_run_folder, with `extra_files` such as the
/// video's name): a link, FIFO, device or hard link there is refused with InputError
/// before anything is written. With `force`, removes only the files a run writes, by name
/// (run_folder.hpp's kRunFiles, `extra_files`, the temporaries, and the numbered files of
/// frames/, particles/ and vtk/, each folder too once empty) and leaves anything else
/// alone. Returns the held lock.
[[nodiscard]] OutputLock prepare_output_dir(const std::filesystem::path& dir, bool force,
                                            const std::vector<std::string>& extra_files = {});

/// Why `name` cannot be a file the run writes directly inside its output folder, or ""
/// if it can: it must be a plain name (no '/', not "." or "..", no quote, backslash or
/// control character) and none of the run's own files (diagnostics.csv, run.json, ...).
std::string output_name_problem(const std::string& name);

/// Removes DIR/`name` if `name` passes output_name_problem and DIR/`name` is a plain file
/// (one link; not a link, folder or special file). Returns whether a file was removed.
bool remove_output_file(const std::filesystem::path& dir, const std::string& name);

}  // namespace sph::io

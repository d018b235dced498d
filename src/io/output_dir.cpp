#include "output_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "io_error.hpp"
#include "run_folder.hpp"

namespace sph::io {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const fs::path& path, bool durable)
    : path_(path), temporary_(temporary_path(path)), durable_(durable) {
  // A new name of this process's, created exclusively and never through a link, so that
  // nothing planted under it (a link to a file elsewhere) is ever written to.
  fd_ = create_new_file(temporary_);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(temporary_.c_str());
  }
}

void AtomicFile::fail(const char* what) {
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  ::unlink(temporary_.c_str());
  throw IoError(path_, std::string(what) + ": " + std::strerror(error));
}

void AtomicFile::append(const char* data, std::size_t left) {
  while (left > 0) {
    const ssize_t written = ::write(fd_, data, left);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) fail("write failed");
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

void AtomicFile::commit() {
  if (durable_ && ::fsync(fd_) != 0) fail("fsync failed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw IoError(path_, std::string("write failed: ") + std::strerror(error));
  }
  if (::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    throw IoError(path_, "cannot rename from " + temporary_.string() + ": " + std::strerror(error));
  }
  if (durable_) {
    // The rename is durable once the folder's entry is on disk.
    const fs::path folder = path_.has_parent_path() ? path_.parent_path() : fs::path(".");
    const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
      ::fsync(dir);
      ::close(dir);
    }
  }
}

void write_file_atomically(const fs::path& path, const std::string& text, bool durable) {
  AtomicFile file(path, durable);
  file.append(text);
  file.commit();
}

namespace {

/// The pid written in the lock file at `fd`, as text ("unknown" if unreadable).
std::string lock_holder(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  std::string pid(buffer, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' '))
    pid.pop_back();
  return pid.empty() ? "unknown" : pid;
}

[[noreturn]] void throw_in_use(const fs::path& dir, int fd) {
  const std::string pid = lock_holder(fd);
  ::close(fd);
  throw InputError(dir, "output folder is in use by another sph-render run (pid " + pid +
                            "); wait for it to end or choose another --out");
}

bool empty_but_the_lock(const fs::path& dir) {
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().filename() != kLockFileName) return false;
  }
  return true;
}

/// Removes `path` if it is a plain file (checked by check_run_folder before), or a link
/// (the link itself, never what it points to).
void remove_own_file(const fs::path& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
    throw IoError(path, std::string("cannot remove: ") + std::strerror(errno));
  }
}

/// What --force removes: the files a run writes, by name (kRunFiles, `extra_files`, the
/// temporaries, and the numbered files and temporaries of kRunSubfolders, whose folders go
/// too once empty). Anything else in the folder stays.
void remove_run_outputs(const fs::path& dir, const std::vector<std::string>& extra_files) {
  for (const char* name : kRunFiles)
    remove_own_file(dir / name);
  for (const std::string& name : extra_files)
    remove_own_file(dir / name);
  const auto remove_entries_where = [](const fs::path& folder, auto&& also) {
    std::error_code error;
    std::vector<fs::path> doomed;
    for (const auto& entry : fs::directory_iterator(folder, error)) {
      const std::string name = entry.path().filename().string();
      if (also(name)) doomed.push_back(entry.path());
    }
    if (error) throw IoError(folder, "cannot list: " + error.message());
    for (const fs::path& path : doomed)
      remove_own_file(path);
  };
  remove_entries_where(
      dir, [&](const std::string& name) { return is_run_temporary(name, extra_files); });
  for (const RunSubfolder& folder : kRunSubfolders) {
    const fs::path sub = dir / folder.name;
    std::error_code error;
    if (!fs::is_directory(fs::symlink_status(sub, error))) continue;
    remove_entries_where(sub, [&](const std::string& name) { return is_run_file(name, folder); });
    ::rmdir(sub.c_str());  // only if empty: a user's files in it stay, and so does it
  }
}

}  // namespace

OutputLock::OutputLock(const fs::path& dir) {
  const fs::path path = dir / kLockFileName;
  // Never through a link, never a FIFO or device, never a hard link to a file elsewhere:
  // the lock file is truncated and written below.
  check_plain_file(path);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (fd < 0) throw IoError(path, std::string("cannot create lock file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_nlink != 1) {
    ::close(fd);
    check_plain_file(path);  // names what it is
    throw InputError(path, "is not a plain file with one link");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) throw_in_use(dir, fd);
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    const int error = errno;
    ::close(fd);
    throw IoError(path, std::string("cannot write lock file: ") + std::strerror(error));
  }
  fd_ = fd;
}

namespace {

/// Empties the lock file (the pid is only true while the lock is held), then closes it,
/// which drops the flock.
void release(int fd) {
  if (fd < 0) return;
  if (::ftruncate(fd, 0) != 0) {
    // a stale pid is harmless: it is read only while the lock is held
  }
  ::close(fd);
}

}  // namespace

OutputLock::~OutputLock() {
  release(fd_);
}

OutputLock::OutputLock(OutputLock&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    release(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void check_output_dir_free(const fs::path& dir) {
  const fs::path path = dir / kLockFileName;
  if (!plain_file_problem(path).empty()) return;  // refused by check_run_folder, not held
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return;  // no lock file: nobody holds the folder
  // A shared lock is refused while another process holds the exclusive one.
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0) throw_in_use(dir, fd);
  ::close(fd);
}

OutputLock prepare_output_dir(const fs::path& dir, bool force,
                              const std::vector<std::string>& extra_files) {
  std::error_code error;
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error)) throw IoError(dir, "exists and is not a folder");
    check_output_dir_free(dir);
    if (!empty_but_the_lock(dir) && !force) {
      throw IoError(dir,
                    "output folder exists and is not empty; pass --force to replace the "
                    "files a run writes there");
    }
    // Before anything is written: nothing planted under a name the run writes.
    check_run_folder(dir, extra_files);
  }
  fs::create_directories(dir, error);
  if (error) throw IoError(dir, "cannot create output folder: " + error.message());
  OutputLock lock(dir);
  if (force) remove_run_outputs(dir, extra_files);
  // Probe that the folder is writable now rather than after the first step.
  const fs::path probe = temporary_path(dir / ".write-test");
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw IoError(dir, std::string("output folder is not writable: ") + std::strerror(errno));
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return lock;
}

std::string output_name_problem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name == "." || name == "..") return "must be a file name, not '" + name + "'";
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '/') return "must be a plain file name inside the output folder (no '/')";
    if (c == '\'' || c == '"' || c == '\\' || u < 0x20 || u == 0x7f) {
      return "must not hold quotes, backslashes or control characters";
    }
  }
  for (const char* own : kRunFiles) {
    if (name == own) return "'" + name + "' is one of the files the run writes";
  }
  for (const RunSubfolder& own : kRunSubfolders) {
    if (name == own.name) return "'" + name + "' is one of the folders the run writes";
  }
  if (name == kLockFileName || !temporary_of(name).empty() || name.starts_with(".partial-") ||
      name.starts_with(".write-test")) {
    return "'" + name + "' is one of the files the run writes";
  }
  return "";
}

bool remove_output_file(const fs::path& dir, const std::string& name) {
  if (!output_name_problem(name).empty()) return false;
  const fs::path path = dir / name;
  if (!plain_file_problem(path, false).empty()) return false;
  return ::unlink(path.c_str()) == 0;
}

}  // namespace sph::io

#include "run_folder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "io_error.hpp"
#include "output_dir.hpp"

namespace sph::io {

namespace fs = std::filesystem;

namespace {

/// What a file of this mode is, in words, for the refusal.
std::string kind_of(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISDIR(mode)) return "a folder";
  return "not a regular file";
}

/// The problem with a file of status `st` where a plain file is expected, or "".
std::string plain_status_problem(const struct stat& st) {
  if (!S_ISREG(st.st_mode)) return "is " + kind_of(st.st_mode);
  if (st.st_nlink != 1) {
    return "is a hard link (" + std::to_string(st.st_nlink) +
           " links): it shares its bytes with a file elsewhere";
  }
  return "";
}

[[noreturn]] void refuse(const fs::path& path, const std::string& problem) {
  throw InputError(path, problem +
                             "; a run opens only plain files and folders of its own in its "
                             "folder: remove it, or choose another --out");
}

void check_folder_entries(const fs::path& dir, const RunSubfolder& folder) {
  std::error_code error;
  fs::directory_iterator it(dir, error);
  if (error) throw IoError(dir, "cannot list: " + error.message());
  for (const auto& entry : it) {
    const std::string name = entry.path().filename().string();
    if (is_run_file(name, folder)) check_plain_file(entry.path());
  }
}

}  // namespace

std::string_view temporary_of(std::string_view name) {
  const std::size_t tmp = name.rfind(".tmp");
  if (tmp == std::string_view::npos || tmp == 0 || (name[0] == '.' && tmp == 1)) return {};
  const std::string_view rest = name.substr(tmp + 4);
  if (!rest.empty() && (rest.size() < 2 || rest[0] != '-')) return {};
  return name.substr(0, tmp);
}

bool is_run_temporary(std::string_view name, const std::vector<std::string>& extra_files) {
  if (name.starts_with(".partial-") || name.starts_with(".write-test")) return true;
  std::string_view base = temporary_of(name);
  if (base.empty()) return false;
  if (base.starts_with('.')) base.remove_prefix(1);  // .NAME.tmp-SUFFIX
  for (const char* own : kRunFiles) {
    if (base == own) return true;
  }
  for (const std::string& own : extra_files) {
    if (base == own) return true;
  }
  return false;
}

bool is_run_file(std::string_view name, const RunSubfolder& folder) {
  if (is_numbered_name(name, folder)) return true;
  std::string_view base = temporary_of(name);
  if (base.starts_with('.')) base.remove_prefix(1);
  return !base.empty() && is_numbered_name(base, folder);
}

bool is_numbered_name(std::string_view name, const RunSubfolder& folder) {
  const std::string_view prefix = folder.prefix, suffix = folder.suffix;
  if (name.size() < prefix.size() + suffix.size() + 1 || !name.starts_with(prefix) ||
      !name.ends_with(suffix)) {
    return false;
  }
  const std::string_view digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  for (const char c : digits) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

std::string plain_file_problem(const fs::path& path, bool missing_ok) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT && missing_ok) return "";
    return std::string("cannot be examined: ") + std::strerror(errno);
  }
  return plain_status_problem(st);
}

void check_plain_file(const fs::path& path) {
  if (const std::string problem = plain_file_problem(path); !problem.empty()) {
    refuse(path, problem);
  }
}

void check_plain_folder(const fs::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw IoError(path, std::string("cannot be examined: ") + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) refuse(path, "is " + kind_of(st.st_mode) + " where a folder belongs");
}

void check_run_folder(const fs::path& dir, const std::vector<std::string>& extra_files) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) return;  // a new folder: nothing planted
  if (!S_ISDIR(st.st_mode)) throw IoError(dir, "exists and is not a folder");
  for (const char* name : kRunFiles)
    check_plain_file(dir / name);
  check_plain_file(dir / kLockFileName);
  for (const std::string& name : extra_files)
    check_plain_file(dir / name);
  std::error_code error;
  fs::directory_iterator it(dir, error);
  if (error) throw IoError(dir, "cannot list: " + error.message());
  for (const auto& entry : it) {
    if (is_run_temporary(entry.path().filename().string(), extra_files)) {
      check_plain_file(entry.path());
    }
  }
  for (const RunSubfolder& folder : kRunSubfolders) {
    const fs::path sub = dir / folder.name;
    check_plain_folder(sub);
    if (fs::is_directory(fs::symlink_status(sub, error))) check_folder_entries(sub, folder);
  }
}

void make_run_subfolder(const fs::path& path) {
  if (::mkdir(path.c_str(), 0755) != 0 && errno != EEXIST) {
    throw IoError(path, std::string("cannot create folder: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    throw IoError(path, std::string("cannot be examined: ") + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode)) refuse(path, "is " + kind_of(st.st_mode) + " where a folder belongs");
}

int open_plain_file(const fs::path& path, int flags, const std::string& what) {
  // A device is refused by its lstat before it is opened (opening one can act on it).
  struct stat before {};
  if (::lstat(path.c_str(), &before) == 0 && !S_ISREG(before.st_mode)) {
    refuse(path, plain_status_problem(before));
  }
  const int fd = ::open(path.c_str(), flags | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ELOOP) refuse(path, "is a symbolic link");
    throw InputError(path, "cannot read " + what + ": " + std::strerror(errno));
  }
  struct stat st {};
  std::string problem = ::fstat(fd, &st) != 0
                            ? std::string("cannot be examined: ") + std::strerror(errno)
                            : plain_status_problem(st);
  if (problem.empty()) {
    const int status = ::fcntl(fd, F_GETFL);
    if (status < 0 || ::fcntl(fd, F_SETFL, status & ~O_NONBLOCK) != 0) {
      problem = std::string("cannot be opened: ") + std::strerror(errno);
    }
  }
  if (!problem.empty()) {
    ::close(fd);
    refuse(path, problem);
  }
  return fd;
}

std::string read_plain_file(const fs::path& path, std::uint64_t max_bytes,
                            const std::string& what) {
  const int fd = open_plain_file(path, O_RDONLY, what);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size < 0) {
    const int error = errno;
    ::close(fd);
    throw InputError(path, std::string("cannot be examined: ") + std::strerror(error));
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    ::close(fd);
    throw InputError(path, "is " + std::to_string(size) + " bytes, more than the " +
                               std::to_string(max_bytes) + " this file can hold");
  }
  std::string bytes;
  bytes.resize(static_cast<std::size_t>(size));
  std::size_t have = 0;
  while (have < bytes.size()) {
    const ssize_t got = ::read(fd, bytes.data() + have, bytes.size() - have);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(path, "cannot read " + what + ": " + std::strerror(error));
    }
    if (got == 0) break;  // shrank meanwhile: what is there
    have += static_cast<std::size_t>(got);
  }
  ::close(fd);
  bytes.resize(have);
  return bytes;
}

int create_new_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int error = errno;
    if (error == EEXIST) {
      std::string problem = plain_file_problem(path, false);
      if (problem.empty()) problem = "exists";
      throw IoError(path, "cannot create file: it " + problem);
    }
    throw IoError(path, std::string("cannot create file: ") + std::strerror(error));
  }
  return fd;
}

fs::path temporary_path(const fs::path& path) {
  static std::atomic<unsigned long> counter{0};
  std::string name = path.filename().string();
  name.append(".tmp-");
  name.append(std::to_string(::getpid()));
  name.append("-");
  name.append(std::to_string(counter++));
  return path.parent_path() / name;
}

}  // namespace sph::io

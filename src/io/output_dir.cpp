#include "output_dir.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "io_error.hpp"

namespace sph::io {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(const fs::path& path, bool durable)
    : path_(path), temporary_(path.string() + ".tmp"), durable_(durable) {
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw IoError(temporary_, std::string("cannot create file: ") + std::strerror(errno));
  }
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

void prepare_output_dir(const fs::path& dir, bool force) {
  std::error_code error;
  if (fs::exists(dir, error)) {
    if (!fs::is_directory(dir, error)) throw IoError(dir, "exists and is not a folder");
    if (!fs::is_empty(dir, error)) {
      if (!force) {
        throw IoError(dir,
                      "output folder exists and is not empty; pass --force to replace the "
                      "files a run writes there");
      }
      for (const char* name : {"diagnostics.csv", "run.json", "diagnostics.png", "particles",
                               "frames", "checkpoint.bin", "vtk", "particles.pvd"}) {
        fs::remove_all(dir / name, error);
        if (error) throw IoError(dir / name, "cannot remove: " + error.message());
      }
      for (const auto& entry : fs::directory_iterator(dir, error)) {
        if (entry.path().extension() == ".mp4") fs::remove(entry.path(), error);
      }
    }
  }
  fs::create_directories(dir, error);
  if (error) throw IoError(dir, "cannot create output folder: " + error.message());
  // Probe that the folder is writable now rather than after the first step.
  const fs::path probe = dir / ".write-test";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw IoError(dir, std::string("output folder is not writable: ") + std::strerror(errno));
  }
  ::close(fd);
  fs::remove(probe, error);
}

}  // namespace sph::io

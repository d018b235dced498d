#pragma once
/// \file frame_writer.hpp
/// PNG encoding on a worker thread, so frames are written while the simulation runs on.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "render/image.hpp"
#include "render/png_io.hpp"

namespace sph::render {

/// A bounded queue of (image, path) drained by one writer thread that calls write_png.
/// submit() blocks while `capacity` frames are waiting (back-pressure keeps memory bounded:
/// capacity x 3 x width x height bytes). The first write error is kept: later submit() calls
/// and finish() throw std::runtime_error with its message, and nothing more is written.
class FrameWriter {
 public:
  /// `capacity` >= 1: frames that may wait; `compression_level`: see write_png.
  explicit FrameWriter(std::size_t capacity = 4, int compression_level = default_png_compression);
  /// Joins the thread after writing what is queued; errors are dropped here (call finish()).
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// Queues `image` to be written to `path`; blocks while the queue is full. Throws
  /// std::runtime_error if an earlier write failed or finish() was called.
  void submit(Image image, std::filesystem::path path);
  /// Waits until every queued frame is written and stops the thread. Throws
  /// std::runtime_error if any write failed. Idempotent.
  void finish();

  /// Frames written so far.
  std::size_t written() const;
  /// Whether nothing is queued or being written.
  bool idle() const;
  /// The first error message, or "" if none.
  std::string error() const;

 private:
  void run();

  std::size_t capacity_;
  int compression_level_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_;
  std::condition_variable not_full_;
  std::deque<std::pair<Image, std::filesystem::path>> queue_;
  std::size_t written_ = 0;
  std::string error_;
  bool stopping_ = false;
  bool writing_ = false;  ///< run() is encoding a frame (without the lock)
  std::thread thread_;
};

}  // namespace sph::render

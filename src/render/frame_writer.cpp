#include "render/frame_writer.hpp"

#include <stdexcept>

namespace sph::render {

FrameWriter::FrameWriter(std::size_t capacity, int compression_level)
    : capacity_(capacity < 1 ? 1 : capacity), compression_level_(compression_level) {
  thread_ = std::thread([this] { run(); });
}

FrameWriter::~FrameWriter() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  not_empty_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FrameWriter::submit(Image image, std::filesystem::path path) {
  std::unique_lock lock(mutex_);
  not_full_.wait(lock, [this] { return queue_.size() < capacity_ || !error_.empty(); });
  if (!error_.empty()) throw std::runtime_error("frame writer: " + error_);
  if (stopping_) throw std::runtime_error("frame writer: submit after finish");
  queue_.emplace_back(std::move(image), std::move(path));
  lock.unlock();
  not_empty_.notify_one();
}

void FrameWriter::finish() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  not_empty_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  if (!error_.empty()) throw std::runtime_error("frame writer: " + error_);
}

std::size_t FrameWriter::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

bool FrameWriter::idle() const {
  std::lock_guard lock(mutex_);
  return queue_.empty() && !writing_;
}

std::string FrameWriter::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void FrameWriter::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    not_empty_.wait(lock, [this] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;  // stopping and drained
    auto [image, path] = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    lock.unlock();
    not_full_.notify_one();
    std::string failure;
    try {
      write_png(path, image, compression_level_);
    } catch (const std::exception& e) {
      failure = e.what();
    }
    lock.lock();
    writing_ = false;
    if (failure.empty()) {
      ++written_;
    } else if (error_.empty()) {
      error_ = failure;
      queue_.clear();  // nothing more is written after the first failure
      not_full_.notify_all();
    }
  }
}

}  // namespace sph::render

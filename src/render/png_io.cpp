#include "render/png_io.hpp"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

namespace sph::render {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned long> counter{0};
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  std::string name(".");
  name.append(path.filename().string());
  name.append(".tmp-");
  name.append(std::to_string(getpid()));
  name.append("-");
  name.append(std::to_string(counter++));
  return path.parent_path() / name;
}

/// Writes the PNG stream to an open file; returns an error message or "".
std::string encode(std::FILE* file, const Image& image, int compression_level) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return "png_create_write_struct failed";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return "png_create_info_struct failed";
  }
  // libpng reports errors by longjmp; nothing with a destructor lives between here and the
  // end of the block below, so the jump is safe.
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.pixel(0, y));
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return "libpng error while encoding";
  }
  png_init_io(png, file);
  png_set_compression_level(png, compression_level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);  // see default_png_compression
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return "";
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image, int compression_level) {
  if (image.empty() || image.rgb.size() != 3 * static_cast<std::size_t>(image.width) *
                                               static_cast<std::size_t>(image.height)) {
    throw std::runtime_error("write_png " + path.string() + ": malformed image");
  }
  const std::filesystem::path temp = temporary_name(path);
  // A new file of this process's, never an existing one, never through a link (a link
  // planted under the temporary's name is refused, not written to); renamed into place.
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  std::FILE* raw = fd >= 0 ? ::fdopen(fd, "wb") : nullptr;
  if (fd >= 0 && !raw) ::close(fd);
  if (!raw) {
    throw std::runtime_error("write_png " + path.string() + ": cannot create " + temp.string() +
                             ": " + std::strerror(errno));
  }
  std::string error = encode(raw, image, compression_level);
  if (error.empty() && std::fflush(raw) != 0) error = std::strerror(errno);
  if (std::fclose(raw) != 0 && error.empty()) error = std::strerror(errno);
  if (error.empty()) {
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (!ec) return;
    error = "rename: " + ec.message();
  }
  std::error_code ignored;
  std::filesystem::remove(temp, ignored);
  throw std::runtime_error("write_png " + path.string() + ": " + error);
}

Image read_png(const std::filesystem::path& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    throw std::runtime_error("read_png " + path.string() + ": " + png.message);
  }
  png.format = PNG_FORMAT_RGB;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgb.resize(PNG_IMAGE_SIZE(png));
  const png_color black{0, 0, 0};
  if (!png_image_finish_read(&png, &black, image.rgb.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png " + path.string() + ": " + message);
  }
  return image;
}

}  // namespace sph::render

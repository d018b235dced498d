#include "render/frame_writer.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "render_lattice.hpp"

namespace sph::render {
namespace {

namespace fs = std::filesystem;

std::string frame_name(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", k);
  return name;
}

// More frames than the queue holds: submit() must block rather than drop, and every frame
// must arrive intact.
TEST(FrameWriter, WritesEveryFrameInOrderWithBoundedQueue) {
  const fs::path dir = testing::test_output("frame_writer");
  fs::remove_all(dir);
  fs::create_directories(dir);
  FrameWriter writer(2);
  EXPECT_TRUE(writer.idle());
  for (int k = 0; k < 12; ++k) {
    writer.submit(Image(24, 16, static_cast<std::uint8_t>(10 * k), 7, 9), dir / frame_name(k));
  }
  writer.finish();
  EXPECT_TRUE(writer.idle());
  EXPECT_EQ(writer.written(), 12u);
  EXPECT_EQ(writer.error(), "");
  for (int k = 0; k < 12; ++k) {
    const Image back = read_png(dir / frame_name(k));
    EXPECT_EQ(back.pixel(3, 3)[0], 10 * k);
  }
  writer.finish();  // idempotent
}

TEST(FrameWriter, ReportsTheFirstError) {
  FrameWriter writer(1);
  writer.submit(Image(8, 8), "/nonexistent-dir/frame.png");
  EXPECT_THROW(writer.finish(), std::runtime_error);
  EXPECT_NE(writer.error().find("/nonexistent-dir"), std::string::npos);
  EXPECT_THROW(writer.submit(Image(8, 8), testing::test_output("never.png")), std::runtime_error);
}

TEST(FrameWriter, DestructorDrainsTheQueue) {
  const fs::path path = testing::test_output("frame_writer_dtor.png");
  fs::remove(path);
  {
    FrameWriter writer;
    writer.submit(Image(8, 8, 1, 2, 3), path);
  }
  EXPECT_TRUE(fs::exists(path));
}

}  // namespace
}  // namespace sph::render

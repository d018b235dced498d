// Every input the scene fuzzer ever found a crash with (tests/fuzz-regressions/, one file
// each, named after what it broke) and the shipped scenes it is seeded with, replayed
// through the fuzz harness in the normal build: each must come back without a crash.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs_in(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> files;
  std::error_code error;  // a missing folder gives no files (and the callers fail)
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
    if (!extension.empty() && entry.path().extension() != extension) continue;
    files.push_back(entry.path());
  }
  return files;
}

void replay(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  SCOPED_TRACE(path.string());
  EXPECT_EQ(
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
}

// The folder holds the inputs of the crashes fixed so far (at least the five toml++ ones):
// an empty or missing folder is a lost corpus, not a pass.
TEST(FuzzRegressions, EveryFoundCrashInputRunsClean) {
  const auto files = inputs_in(fs::path(SPH_SOURCE_DIR) / "tests" / "fuzz-regressions", "");
  ASSERT_GE(files.size(), 5u) << "tests/fuzz-regressions lost its inputs";
  for (const fs::path& file : files)
    replay(file);
  RecordProperty("inputs", static_cast<int>(files.size()));
}

TEST(FuzzRegressions, SeedScenesRunClean) {
  const auto files = inputs_in(fs::path(SPH_SOURCE_DIR) / "assets" / "scenes", ".toml");
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files)
    replay(file);
}

std::string refusal(const std::string& text) {
  try {
    sph::scene::parse_scene(text, "scene.toml");
  } catch (const sph::scene::SceneError& e) {
    return e.what();
  }
  return "";
}

// The first crash the fuzzer found: toml++ 3.3 reaches TOML_UNREACHABLE (undefined
// behaviour) on some non-ASCII code points wherever it tests for whitespace. The loader
// refuses them, naming the place, except in comments, which toml++ reads safely.
TEST(FuzzRegressions, CodePointsTomlMishandlesAreRefusedOutsideComments) {
  EXPECT_NE(refusal("jit\xd2\x88").find("scene.toml:1:4: character U+0488 outside a comment"),
            std::string::npos)
      << refusal("jit\xd2\x88");
  EXPECT_NE(refusal("s = \"\"\"\\\n\xc2\xa7\"\"\"\n").find("scene.toml:2:1: character U+00A7"),
            std::string::npos);
  EXPECT_NE(refusal("description = \"\xcf\x81\"\n").find("\\u03C1"), std::string::npos);
  EXPECT_NE(refusal("\xef\xba\xbfname = 1\n").find("U+FEBF"), std::string::npos);
  // In comments they are harmless; other non-ASCII text is left to toml++.
  EXPECT_EQ(refusal("# \xcf\x81 = rho\ndescription = \"x\" # \xc2\xb5\n"), "");
  EXPECT_EQ(refusal("description = \"Taylor\xe2\x80\x93Green\"\n"), "");
  EXPECT_EQ(refusal("description = \"#\" # \xcf\x81\n"), "");
}

}  // namespace

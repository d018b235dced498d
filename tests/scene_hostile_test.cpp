// A scene file is input from anyone: the loader refuses, with a SceneError naming file, line
// and key, every name that could leave the run's folder or reach a shell, every count or
// loop bound that could overflow or run away, every expression that is not a pure
// expression of x and y, and an empty scene; it names the key the user set, quotes at most
// ~60 bytes of a value, and its defaults are a fluid that stays at rest. The corpus
// tests/hostile-scenes/ replays attacks through the loader.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sph/config.hpp"
#include "sph/simulation.hpp"

namespace {

namespace fs = std::filesystem;
using sph::scene::SceneError;

/// The longest message a refusal of a huge value may give [bytes].
constexpr std::size_t short_message = 400;

struct Refusal {
  bool refused = false;
  std::string key;
  std::string message;
};

Refusal refusal(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    sph::scene::parse_scene(text, "hostile.toml", overrides);
  } catch (const SceneError& error) {
    return {true, error.key(), error.what()};
  }
  return {};
}

/// A closed-box scene with a wall, for keys that matter only with walls.
const std::string boxed = "[domain]\nperiodic_x = false\n[walls]\nsides = [\"left\"]\n";

// ---------------------------------------------------------------------------------------------
// Names: a file name inside the output folder and an argument to helper programs.

TEST(Names, RefuseSeparatorsDotsQuotesControlsAndLeadingDashOrDot) {
  for (const std::string bad : {"a/b", "a\\\\b", "..", "a..b", "x'y", "x\\\"y", "x`y", "a\\tb",
                                "a\\u007fb", "-rf", ".hidden", ""}) {
    SCOPED_TRACE(bad);
    const Refusal name = refusal("name = \"" + bad + "\"\n");
    EXPECT_TRUE(name.refused);
    EXPECT_EQ(name.key, "name");
    EXPECT_NE(name.message.find("hostile.toml:1:"), std::string::npos) << name.message;
    const Refusal video = refusal("[output]\nvideo_name = \"" + bad + ".mp4\"\n");
    EXPECT_TRUE(video.refused);
    EXPECT_EQ(video.key, "output.video_name");
    EXPECT_NE(video.message.find("hostile.toml:2:"), std::string::npos) << video.message;
  }
}

TEST(Names, AcceptOrdinaryNames) {
  for (const std::string good :
       {"taylor_green", "run-2", "tg 50x50", "r\\u00e9sum\\u00e9", "a.b"}) {
    SCOPED_TRACE(good);
    EXPECT_FALSE(refusal("name = \"" + good + "\"\n").refused);
    EXPECT_FALSE(refusal("[output]\nvideo_name = \"" + good + ".mp4\"\n").refused);
  }
}

// The limit is 100 bytes; a 300-byte name fails at load time, not when the run ends.
TEST(Names, HaveALengthLimit) {
  EXPECT_FALSE(refusal("name = \"" + std::string(100, 'n') + "\"\n").refused);
  const Refusal long_name = refusal("name = \"" + std::string(300, 'n') + "\"\n");
  EXPECT_EQ(long_name.key, "name");
  EXPECT_NE(long_name.message.find("300 bytes long, more than 100"), std::string::npos);
  // A video name's stem has the same limit (so the default, name + ".mp4", always passes).
  EXPECT_EQ(refusal("[output]\nvideo_name = \"" + std::string(101, 'n') + ".mp4\"\n").key,
            "output.video_name");
}

// A video name must be an .mp4, which no file the run writes is (diagnostics.csv, run.json,
// checkpoint.bin, ...), and must have a stem.
TEST(Names, VideoNameIsAnMp4OtherThanTheRunsFiles) {
  for (const std::string bad : {"diagnostics.csv", "run.json", "checkpoint.bin", "frames", ".mp4",
                                "video.MP4", "video.mp4.sh"}) {
    SCOPED_TRACE(bad);
    const Refusal video = refusal("[output]\nvideo_name = \"" + bad + "\"\n");
    EXPECT_EQ(video.key, "output.video_name");
  }
  EXPECT_NE(refusal("[output]\nvideo_name = \"run.json\"\n").message.find("must end in \".mp4\""),
            std::string::npos);
}

// A bad default name (the file's stem) is reported at `name` and says it is the default.
TEST(Names, ABadFileStemIsReportedAsTheDefault) {
  Refusal stem;
  try {
    sph::scene::parse_scene("[time]\nt_end = 1.0\n", "it's.toml");
  } catch (const SceneError& error) {
    stem = {true, error.key(), error.what()};
  }
  EXPECT_EQ(stem.key, "name");
  EXPECT_NE(stem.message.find("the default (the file's stem)"), std::string::npos) << stem.message;
}

// ---------------------------------------------------------------------------------------------
// Keys: the unknown-key check and the reader agree on what a key is. A quoted key is one
// segment, dots included: `"time.t_end"` is not time.t_end, and is refused as unknown
// (it used to pass the check, which joined the segments with dots, and be ignored by the
// reader, which split them again: the run took the default).

TEST(Keys, AQuotedKeyHoldingADotIsOneUnknownKey) {
  struct Case {
    std::string scene;
    std::string key;  // as the message names it
    int line;
  };
  for (const Case& c : std::vector<Case>{
           {"\"time.t_end\" = -1\n", "\"time.t_end\"", 1},
           {"[time]\nt_end = 1.0\n[\"time.x\"]\n", "\"time.x\"", 3},
           {"[\"time.t_end\"]\n", "\"time.t_end\"", 1},
           {"[fluid]\n\"viscosity.alpha\" = -1\n", "fluid.\"viscosity.alpha\"", 2},
           {"\"fluid.viscosity\" = { alpha = -1 }\n", "\"fluid.viscosity\"", 1},
           {"[time]\nt_end = 1.0\n[\"fluid.viscosity\"]\nalpha = -1\n", "\"fluid.viscosity\"", 3},
           {"time.\"t_end.x\" = 1\n", "time.\"t_end.x\"", 1},
       }) {
    SCOPED_TRACE(c.scene);
    const Refusal error = refusal(c.scene);
    ASSERT_TRUE(error.refused) << "the key was silently ignored";
    EXPECT_EQ(error.key, c.key) << error.message;
    EXPECT_NE(error.message.find("hostile.toml:" + std::to_string(c.line) + ":"), std::string::npos)
        << error.message;
    EXPECT_NE(error.message.find("unknown"), std::string::npos) << error.message;
  }
}

// The spellings TOML reads as the same key are the key: each is read (and -1 refused).
TEST(Keys, QuotedSegmentsWithoutDotsAreTheKeyItself) {
  for (const std::string scene :
       {"[time]\n\"t_end\" = -1\n", "\"time\".t_end = -1\n", "\"time\".\"t_end\" = -1\n",
        "['time']\n't_end' = -1\n", "time = { t_end = -1 }\n", "[\"time\"]\nt_end = -1\n"}) {
    SCOPED_TRACE(scene);
    const Refusal error = refusal(scene);
    EXPECT_EQ(error.key, "time.t_end") << error.message;
    EXPECT_NE(error.message.find(", got -1"), std::string::npos) << error.message;
  }
}

// Other names that are no key: empty segments, spaces, an array of tables.
TEST(Keys, EmptyAndSpacedNamesAreUnknown) {
  for (const std::string scene : {"\"\" = 1\n", "[time]\n\"\" = 1\n", "[\"\".time]\nt_end = -1\n",
                                  "[time]\n\"t_end \" = -1\n", "[[time]]\nt_end = -1\n"}) {
    SCOPED_TRACE(scene);
    EXPECT_TRUE(refusal(scene).refused);
  }
}

// ---------------------------------------------------------------------------------------------
// Nesting and size are bounded before the TOML parser sees the text: toml++ recurses once
// per level, and a table header, an array or an inline table 50,000 levels deep crashed it
// (SIGSEGV, its stack). The limits: 64 levels, 1 MiB of scene, 16 KiB a string, 1000
// wall segments.

TEST(Bounds, DeepNestingIsRefusedBeforeParsing) {
  const std::string deep = std::string(50000, '[');
  std::string dotted = "a";
  for (int i = 0; i < 50000; ++i)
    dotted += ".a";
  std::string inline_tables = "x = ";
  for (int i = 0; i < 50000; ++i)
    inline_tables += "{a=";
  struct Case {
    std::string label, scene, key;
    int line;
  };
  for (const Case& c : std::vector<Case>{
           {"header", "[time]\nt_end = 1.0\n[" + dotted + "]\n", "", 3},
           {"array-of-tables header", "[[" + dotted + "]]\n", "", 1},
           {"dotted key", dotted + " = 1\n", "", 1},
           {"array", "# [[[ in a comment\n[initial]\nu = " + deep + "\n", "initial.u", 3},
           {"inline tables", "\n" + inline_tables + "1\n", "x", 2},
           {"arrays in a table", "[domain]\nsize = " + std::string(65, '[') + "1]\n", "domain.size",
            2},
       }) {
    SCOPED_TRACE(c.label);
    const Refusal error = refusal(c.scene);
    ASSERT_TRUE(error.refused);
    EXPECT_EQ(error.key, c.key) << error.message;
    EXPECT_NE(error.message.find("hostile.toml:" + std::to_string(c.line) + ":"), std::string::npos)
        << error.message;
    EXPECT_NE(error.message.find("more than 64 levels"), std::string::npos) << error.message;
    EXPECT_LT(error.message.size(), short_message) << error.message;
  }
  // An override's value is TOML too.
  const Refusal set = refusal("[time]\nt_end = 1.0\n", {"domain.size=" + deep});
  EXPECT_NE(set.message.find("--set domain.size="), std::string::npos) << set.message;
  EXPECT_NE(set.message.find("more than 64 levels"), std::string::npos) << set.message;
}

// Brackets and dots inside strings and comments are no nesting; 64 levels pass.
TEST(Bounds, NestingInStringsAndCommentsAndUpTo64LevelsPasses) {
  const std::string deep(100, '[');
  // u does not compile: refused at initial.u, after parsing.
  EXPECT_EQ(refusal("# " + deep + "\n[initial]\nu = \"" + deep + "\" # " + deep +
                    "\n[time]\nt_end = 1.0 # " + deep + "\n")
                .key,
            "initial.u");
  EXPECT_EQ(refusal("[initial]\nu = '''\n" + deep + "'''\n").key, "initial.u");
  EXPECT_EQ(refusal("[initial]\nu = \"\"\"\\\"" + deep + "\"\"\"\n").key, "initial.u");
  EXPECT_EQ(refusal("[initial]\nu = '" + deep + "'\n").key, "initial.u");
  std::string header64 = "[a";
  for (int i = 1; i < 64; ++i)
    header64 += ".a";
  const Refusal at_limit = refusal(header64 + "]\n");
  EXPECT_NE(at_limit.message.find("unknown group [a]"), std::string::npos) << at_limit.message;
  const Refusal over = refusal(header64 + ".a]\n");
  EXPECT_NE(over.message.find("more than 64 levels"), std::string::npos) << over.message;
  const Refusal array64 = refusal("x = " + std::string(64, '[') + std::string(64, ']') + "\n");
  EXPECT_NE(array64.message.find("unknown key"), std::string::npos) << array64.message;
  EXPECT_FALSE(refusal("[time]\nt_end = 1.5\ncfl = 0.125\n[domain]\nsize = [1.5, 1.25]\n").refused);
}

TEST(Bounds, ASceneOverOneMebibyteIsRefusedBeforeParsing) {
  const std::string comment = "# " + std::string((1 << 19) - 3, 'c') + "\n";  // 512 KiB
  const std::string scene = "[time]\nt_end = 1.0\n";
  const std::string at_limit =
      comment + "# " + std::string(comment.size() - 3 - scene.size(), 'c') + "\n" + scene;
  ASSERT_EQ(at_limit.size(), 1u << 20);
  EXPECT_FALSE(refusal(at_limit).refused);
  const Refusal big = refusal(comment + at_limit);
  ASSERT_TRUE(big.refused);
  EXPECT_EQ(big.key, "");
  EXPECT_EQ(big.message.rfind("hostile.toml: ", 0), 0u) << big.message;
  EXPECT_NE(big.message.find("more than the 1048576"), std::string::npos) << big.message;
  // A file, refused before it is read.
  const fs::path file = fs::path(SPH_BINARY_DIR) / "hostile_big.toml";
  std::ofstream(file, std::ios::binary) << comment << at_limit;
  try {
    sph::scene::load_scene(file);
    ADD_FAILURE() << "loaded";
  } catch (const SceneError& error) {
    EXPECT_EQ(std::string(error.what()).rfind(file.string() + ": ", 0), 0u) << error.what();
    EXPECT_NE(std::string(error.what()).find("more than the 1048576"), std::string::npos);
  }
}

// Every string the reader takes is at most 16 KiB, in the file or from --set; every array
// is bounded (walls.segments: 1000).
TEST(Bounds, StringsAndArraysAreBounded) {
  const std::string long_text(16 * 1024 + 1, 'd');
  for (const std::string key : {"description", "initial.u", "initial.v", "particles.fill",
                                "walls.region", "output.dye", "output.colormap"}) {
    SCOPED_TRACE(key);
    const Refusal set = refusal("[time]\nt_end = 1.0\n", {key + "=" + long_text});
    EXPECT_EQ(set.key, key) << set.message;
    EXPECT_NE(set.message.find("more than 16384"), std::string::npos) << set.message;
  }
  const Refusal file = refusal("description = \"" + long_text + "\"\n");
  EXPECT_EQ(file.key, "description");
  EXPECT_NE(file.message.find("hostile.toml:1:"), std::string::npos) << file.message;
  EXPECT_FALSE(refusal("description = \"" + long_text.substr(1) + "\"\n").refused);
  std::string segments = "[walls]\nsegments = [";
  for (int i = 0; i < 1001; ++i)
    segments += "[0.1, 0.1, 0.9, 0.1],";
  const Refusal many = refusal(segments + "]\n");
  EXPECT_EQ(many.key, "walls.segments");
  EXPECT_NE(many.message.find("more than 1000"), std::string::npos) << many.message;
}

// ---------------------------------------------------------------------------------------------
// Runs that would not end: the force criterion's factor is bounded like the Courant number,
// by the steps it implies (the step at the pressure's acceleration scale c^2 / h, where
// force_factor sqrt(h / |a|) = force_factor h / c, must reach t_end in at most 1e12 steps).

TEST(Endless, ATinyForceFactorIsRefusedAtItsKey) {
  const Refusal tiny = refusal("[time]\nt_end = 1.0\nadaptive = true\nforce_factor = 1e-300\n");
  EXPECT_EQ(tiny.key, "time.force_factor") << tiny.message;
  EXPECT_NE(tiny.message.find("hostile.toml:4:"), std::string::npos) << tiny.message;
  EXPECT_NE(tiny.message.find("a run that would not end"), std::string::npos) << tiny.message;
  EXPECT_EQ(refusal("[time]\nt_end = 1.0\nadaptive = true\n", {"time.force_factor=1e-15"}).key,
            "time.force_factor");
  // Without the adaptive step the factor is not used; ordinary factors pass.
  EXPECT_FALSE(refusal("[time]\nt_end = 1.0\nforce_factor = 1e-300\n").refused);
  for (const std::string factor : {"0.25", "0.01", "1e-6", "3.0"}) {
    EXPECT_FALSE(
        refusal("[time]\nt_end = 1.0\nadaptive = true\nforce_factor = " + factor + "\n").refused)
        << factor;
  }
}

// ---------------------------------------------------------------------------------------------
// What a run writes it reads back: its name and every string are UTF-8 (run.json is JSON, and
// nlohmann wrote bytes that are not as U+FFFD: --resume then found another name), bounded, and
// the resolved scene of the largest scene the reader accepts reads back.

TEST(WrittenReadsBack, TextThatIsNotUtf8IsRefusedAtItsKey) {
  for (const std::string key : {"name", "description", "output.colormap", "output.video_name",
                                "initial.u", "particles.fill"}) {
    for (const std::string bad : {"a\xff"
                                  "b",
                                  "\xc3", "\xed\xa0\x80", "\xc0\xaf"}) {
      SCOPED_TRACE(key);
      const std::string value = key == "output.video_name" ? bad + ".mp4" : bad;
      const Refusal error = refusal("[time]\nt_end = 1.0\n", {key + "=" + value});
      EXPECT_EQ(error.key, key) << error.message;
      EXPECT_NE(error.message.find("UTF-8"), std::string::npos) << error.message;
    }
  }
  // The default name, the file's stem, too.
  try {
    sph::scene::parse_scene("[time]\nt_end = 1.0\n", "a\xff.toml");
    ADD_FAILURE() << "accepted a stem that is not UTF-8";
  } catch (const SceneError& error) {
    EXPECT_EQ(error.key(), "name");
    EXPECT_NE(std::string(error.what()).find("UTF-8"), std::string::npos) << error.what();
  }
  EXPECT_FALSE(refusal("name = \"r\\u00e9sum\\u00e9 \\U0001F30A\"\n").refused);
}

// The largest resolved scene: every string at 16 KiB of the characters to_toml writes longest
// (\u0001, six bytes each), the most wall segments at full precision. It reads back, under the
// 1 MiB a scene may hold.
TEST(WrittenReadsBack, TheLargestSceneReadsBackFromItsResolvedText) {
  const std::string control = [] {
    std::string text;
    for (int i = 0; i < 16 * 1024; ++i)
      text += "\\u0001";
    return text;
  }();
  std::string sum = "0";
  while (sum.size() + 2 <= 16 * 1024)
    sum += "+x";
  std::string scene = "description = \"" + control + "\"\n[domain]\nperiodic_x = false\n";
  scene += "periodic_y = false\n[initial]\nu = \"" + sum + "\"\nv = \"" + sum + "\"\n";
  scene += "[particles]\nspacing = 0.05\nfill = \"" + sum + "\"\n[output]\ncolormap = \"" +
           control + "\"\ndye = \"" + sum + "\"\n[walls]\nregion = \"" + sum.substr(0, 999) +
           " > 1e300\"\nsegments = [";
  for (int i = 0; i < 1000; ++i)
    scene += "[0.123456789012345, 0.123456789012345, 0.823456789012345, 0.823456789012347],";
  scene += "]\n";
  ASSERT_LT(scene.size(), std::size_t{1} << 20);
  const sph::scene::Scene loaded = sph::scene::parse_scene(scene, "largest.toml");
  const std::string resolved = sph::scene::to_toml(loaded);
  EXPECT_LE(resolved.size(), std::size_t{1} << 20);
  const sph::scene::Scene again = sph::scene::parse_scene(resolved, "largest.toml");
  EXPECT_EQ(sph::scene::to_toml(again), resolved);
  EXPECT_EQ(again.description.size(), 16u * 1024u);
}

// ---------------------------------------------------------------------------------------------
// Counts and loop bounds.

TEST(Counts, WallParticlesAreCountedBeforeTheyAreLaid) {
  const Refusal sides = refusal(boxed, {"walls.spacing=1e-300"});
  EXPECT_EQ(sides.key, "walls.spacing");
  EXPECT_NE(sides.message.find("wall particles, more than 1e+08"), std::string::npos)
      << sides.message;
  EXPECT_EQ(refusal("[walls]\nsegments = [[0.1, 0.1, 0.9, 0.1]]\nspacing = 1e-12\n").key,
            "walls.spacing");
  const Refusal region = refusal("[walls]\nregion = \"x < 0.2\"\nspacing = 1e-7\n");
  EXPECT_EQ(region.key, "walls.spacing");
  EXPECT_NE(region.message.find("outlines walls.region"), std::string::npos) << region.message;
  // Ordinary wall spacings pass.
  EXPECT_FALSE(refusal(boxed, {"walls.spacing=0.001"}).refused);
}

TEST(Counts, LatticeSitesAreBounded) {
  const Refusal sites = refusal("[particles]\nspacing = 1e-300\n");
  EXPECT_EQ(sites.key, "particles.spacing");
  EXPECT_NE(sites.message.find("lattice sites"), std::string::npos) << sites.message;
}

TEST(Counts, FramesPerTimeAndFramesInAllAreBounded) {
  EXPECT_FALSE(refusal("[output]\nfps = 10000\n").refused);
  for (const std::string fps : {"1e10", "1e308", "10000.5"}) {
    EXPECT_EQ(refusal("[output]\nfps = " + fps + "\n").key, "output.fps") << fps;
  }
  // 1e4 fps for 1e3 time units is 1e7 frames, the limit; twice that is refused, at the key
  // the file sets.
  EXPECT_FALSE(refusal("[time]\nt_end = 1000\n[output]\nfps = 10000\n").refused);
  const Refusal frames = refusal("[time]\nt_end = 2000\n[output]\nfps = 10000\n");
  EXPECT_EQ(frames.key, "output.fps");
  EXPECT_NE(frames.message.find("2e+07 frames"), std::string::npos) << frames.message;
  EXPECT_EQ(refusal("[time]\nt_end = 1e9\n").key, "time.t_end");
}

// The colour bar steps through the range: a width that is not a normal number, or that
// vanishes against the values, is refused.
TEST(Counts, ColourRangeWidthIsANormalNumberRelativeToTheValues) {
  for (const std::string range :
       {"[0.0, 1e-320]", "[1000000.0, 1000000.000001]", "[1, 1]", "[2, 1]", "[-1e308, 1e308]"}) {
    EXPECT_EQ(refusal("[output]\ncolor_range = " + range + "\n").key, "output.color_range")
        << range;
  }
  for (const std::string range : {"[0.99, 1.01]", "[0.0, 1e-300]", "[-1e-3, 1e-3]"}) {
    EXPECT_FALSE(refusal("[output]\ncolor_range = " + range + "\n").refused) << range;
  }
}

// ---------------------------------------------------------------------------------------------
// Attribution: each error names the key the user set.

TEST(Attribution, ADerivedDefaultBlamesTheKeyItComesFrom) {
  // The default walls.strength 0.05 c^2 underflows to 0.
  const Refusal tiny_c = refusal("[fluid]\nsound_speed = 1e-308\n");
  EXPECT_EQ(tiny_c.key, "fluid.sound_speed");
  EXPECT_NE(tiny_c.message.find("hostile.toml:2:"), std::string::npos) << tiny_c.message;
  EXPECT_NE(tiny_c.message.find("walls.strength the default"), std::string::npos) << tiny_c.message;
  // With the strength set, the same sound speed is the scene's own business.
  EXPECT_FALSE(refusal("[fluid]\nsound_speed = 1e-308\n[walls]\nstrength = 1.0\n").refused);
}

TEST(Attribution, SmallHOverDxIsReportedAtItsKey) {
  for (const std::string& scene :
       {std::string("[particles]\nh_over_dx = 0.3\n"), boxed + "[particles]\nh_over_dx = 0.3\n"}) {
    const Refusal small_h = refusal(scene);
    EXPECT_EQ(small_h.key, "particles.h_over_dx") << small_h.message;
    EXPECT_NE(small_h.message.find("must lie in [0.5, 3]"), std::string::npos) << small_h.message;
  }
}

// The core's checks report a field of SimulationParams and no TOML key; the scene layer
// names the key that fills it.
TEST(Attribution, CoreChecksNameFieldsAndTheSceneMapsThemToKeys) {
  sph::SimulationParams params;
  params.fluid.eos = sph::EquationOfState::tait;  // gamma 1: (S-16) needs gamma > 1
  try {
    sph::check_fields(params, false);
    FAIL() << "accepted a Tait gamma of 1";
  } catch (const sph::ParamError& error) {
    EXPECT_EQ(error.field(), "fluid.gamma");
    EXPECT_EQ(std::string(error.what()).find("key"), std::string::npos) << error.what();
  }
  const Refusal tait = refusal("[fluid]\neos = \"tait\"\ngamma = 1.0\n");
  EXPECT_EQ(tait.key, "fluid.gamma");
  EXPECT_NE(tait.message.find("hostile.toml:3:"), std::string::npos) << tait.message;
  // Every field the core declares a rule for is filled by some key.
  for (const sph::FieldRule& rule : sph::field_rules()) {
    EXPECT_FALSE(sph::scene::scene_key_of_field(rule.field).empty()) << rule.field;
  }
  EXPECT_EQ(sph::scene::scene_key_of_field("fluid.sound_speed"), "fluid.sound_speed");
  EXPECT_EQ(sph::scene::scene_key_of_field("walls.exponent_1"), "walls.p1");
  EXPECT_EQ(sph::scene::scene_key_of_field("threads"), "");
}

// ---------------------------------------------------------------------------------------------
// Messages quote at most ~60 bytes of a value.

TEST(Messages, QuoteAtMostSixtyBytesOfAValue) {
  const std::string huge(8000, 'x');  // under the 16 KiB of a string
  for (const Refusal& error :
       {refusal("[initial]\nu = \"" + huge + " +\"\n"),
        refusal("[initial]\nu = \"1\"\n", {"initial.u=" + huge + "+"}),
        refusal("[output]\ncolor = \"" + huge + "\"\n"), refusal("name = \"" + huge + "\"\n"),
        refusal("[time]\n" + huge + " = 1\n"), refusal("[time]\nt_end = 1\n", {huge + "=1"})}) {
    EXPECT_TRUE(error.refused);
    EXPECT_LT(error.message.size(), short_message) << error.message.substr(0, 200);
  }
}

// ---------------------------------------------------------------------------------------------
// Expressions are pure expressions of x and y.

TEST(Expressions, AssignmentsAreRefused) {
  for (const std::string bad : {"x=1", "x = 1", "y+=1", "x-=2", "x*=2", "y/=2", "(x=0.5)+1"}) {
    for (const std::string key : {"u", "v"}) {
      const Refusal error = refusal("[initial]\n" + key + " = \"" + bad + "\"\n");
      EXPECT_EQ(error.key, "initial." + key) << bad;
      EXPECT_NE(error.message.find("not an assignment"), std::string::npos) << error.message;
    }
  }
  EXPECT_EQ(refusal("[particles]\nfill = \"x=1\"\n").key, "particles.fill");
  EXPECT_EQ(refusal("[walls]\nregion = \"x=1\"\n").key, "walls.region");
  // Comparisons are expressions.
  for (const std::string good : {"x==0.5", "x<=0.5", "x>=0.5", "x!=0.5", "(x<0.5) == (y<0.5)"}) {
    EXPECT_FALSE(refusal("[particles]\nfill = \"(" + good + ") + 1\"\n").refused) << good;
  }
}

// ---------------------------------------------------------------------------------------------
// The empty scene, and the defaults.

TEST(EmptyScene, IsRefusedSayingWhatASceneNeeds) {
  for (const std::string empty : {"", "# only a comment\n\n# and another\n", "\n\n  \n"}) {
    const Refusal error = refusal(empty);
    EXPECT_TRUE(error.refused);
    EXPECT_EQ(error.key, "");
    EXPECT_EQ(error.message.rfind("hostile.toml: the scene sets no key", 0), 0u) << error.message;
  }
  EXPECT_FALSE(refusal("[time]\nt_end = 1.0\n").refused);
}

/// The largest particle speed of `scene`'s fluid after running to its t_end.
double max_speed_at_end(const std::string& scene_text) {
  sph::scene::Scene scene = sph::scene::parse_scene(scene_text, "at_rest.toml");
  sph::Simulation simulation(scene.sim, sph::scene::make_particles(scene));
  while (simulation.time() < scene.sim.time.t_end) {
    if (simulation.step() != sph::StepStatus::ok) return INFINITY;
  }
  const sph::Particles& p = simulation.particles();
  double fastest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    fastest = std::max(fastest, std::hypot(p.vx[i], p.vy[i]));
  return fastest;
}

// The minimal scene (one key: how long) is the defaults: a square lattice at rest, h/dx 1.3,
// isothermal c = 10. With the default background pressure p(rho0) subtracted it stays at
// rest to round-off over t = 1 (|v| ~ 1e-13 measured; tolerance 1e-9 against the speed
// scale c = 10). With the full pressure in the momentum equation (background_pressure = 0,
// the old default; docs/NUMERICS.md) the same lattice is unstable: |v| passes 0.1 by
// t = 0.3 (0.87 at t = 0.4, 0.99 at t = 1).
TEST(Defaults, AreAFluidThatStaysAtRest) {
  EXPECT_LT(max_speed_at_end("[time]\nt_end = 1.0\n"), 1e-9);
  EXPECT_GT(max_speed_at_end("[time]\nt_end = 0.4\n[fluid]\nbackground_pressure = 0.0\n"), 0.1);
}

// ---------------------------------------------------------------------------------------------
// The corpus: each file says what it attacks and which key must be named ("# expect-key:").

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream content;
  content << in.rdbuf();
  return content.str();
}

TEST(HostileScenes, EachIsRefusedAtItsKeyQuicklyAndBriefly) {
  const fs::path dir = fs::path(SPH_SOURCE_DIR) / "tests" / "hostile-scenes";
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    ++count;
    SCOPED_TRACE(entry.path().filename().string());
    const std::string text = read_text(entry.path());
    const auto tag = text.find("# expect-key: ");
    ASSERT_NE(tag, std::string::npos) << "no '# expect-key:' line";
    const auto start = tag + std::string("# expect-key: ").size();
    std::string expected = text.substr(start, text.find('\n', start) - start);
    if (expected == "-") expected.clear();
    const auto began = std::chrono::steady_clock::now();
    try {
      sph::scene::load_scene(entry.path());
      ADD_FAILURE() << "loaded";
    } catch (const SceneError& error) {
      EXPECT_EQ(error.key(), expected) << error.what();
      EXPECT_EQ(std::string(error.what()).rfind(entry.path().string(), 0), 0u) << error.what();
      EXPECT_LT(std::string(error.what()).size(), short_message) << error.what();
    }
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - began;
    EXPECT_LT(took.count(), 5.0) << "seconds to refuse";
  }
  EXPECT_GE(count, 20);
}

}  // namespace

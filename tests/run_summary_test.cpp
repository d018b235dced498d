#include "io/run_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace sph::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_file(const std::string& name) {
  const fs::path dir = fs::path(SPH_BINARY_DIR) / "test-output" / "run_summary";
  fs::create_directories(dir);
  fs::remove(dir / name);
  return dir / name;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// run.json of `summary`, written and read back by a JSON parser.
nlohmann::json written(const RunSummary& summary, const std::string& name) {
  const fs::path path = fresh_file(name);
  write_run_summary(path, summary);
  return nlohmann::json::parse(read_text(path));
}

// Strings come back byte for byte: quotes, backslashes, every control character, and
// UTF-8 beyond ASCII (a resolved scene can hold any of them in its text and names).
TEST(RunSummary, StringsRoundTripThroughAJsonParser) {
  RunSummary s;
  std::string controls;
  for (char c = 1; c < 0x20; ++c)
    controls += c;
  s.status = "completed";
  s.message = "quote \" backslash \\ slash / controls " + controls + " DEL \x7f";
  s.scene_name = "rho\xe2\x82\x80 \xce\xb1\xce\xb2 \xe6\x97\xa5\xe6\x9c\xac \xf0\x9f\x8c\x8a";
  s.scene_file = "C:\\scenes\\\"odd\".toml";
  s.scene_toml = "[scene]\nname = \"x\\ty\"\n\tdescription = '''a\r\nb'''\n";
  s.momentum_note = std::string("nul \0 inside", 12);
  const nlohmann::json j = written(s, "strings.json");
  EXPECT_EQ(j["status"], s.status);
  EXPECT_EQ(j["message"], s.message);
  EXPECT_EQ(j["scene"], s.scene_name);
  EXPECT_EQ(j["scene_file"], s.scene_file);
  EXPECT_EQ(j["scene_toml"], s.scene_toml);
  EXPECT_EQ(j["momentum_note"].get<std::string>(), s.momentum_note);
}

// A byte sequence that is not UTF-8 (a path from the file system) is written as U+FFFD, and
// the file stays valid JSON rather than the writer throwing.
TEST(RunSummary, BytesThatAreNotUtf8BecomeReplacementCharacters) {
  RunSummary s;
  s.scene_file = "scene\xff\xfe.toml";
  const nlohmann::json j = written(s, "not_utf8.json");
  EXPECT_EQ(j["scene_file"], "scene\xef\xbf\xbd\xef\xbf\xbd.toml");
}

// Doubles read back to the same bits (the physics fields are compared bit for bit between
// runs): round-off-heavy values, the extremes, subnormals, -0; integers stay integers; inf
// and nan, which JSON lacks, become null.
TEST(RunSummary, NumbersRoundTripExactly) {
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      2.0 / 3.0 * 1e-17,
                                      123456789.12345679,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::min(),
                                      std::numeric_limits<double>::denorm_min(),
                                      -0.0,
                                      2.0,
                                      -1.2345678901234567e300};
  for (const double v : values) {
    SCOPED_TRACE(v);
    RunSummary s;
    s.total_mass = v;
    s.time = v;
    s.relative_energy_drift = v;
    s.relative_momentum_drift = -v;
    const nlohmann::json j = written(s, "numbers.json");
    EXPECT_EQ(j["total_mass"].get<double>(), v);
    EXPECT_EQ(std::signbit(j["time"].get<double>()), std::signbit(v));
    EXPECT_EQ(j["relative_energy_drift"].get<double>(), v);
    EXPECT_EQ(j["relative_momentum_drift"].get<double>(), -v);
  }
  RunSummary s;
  s.particles = 9'007'199'254'740'993;  // 2^53 + 1: an integer a double cannot hold
  s.steps = -1;
  s.relative_energy_drift = std::numeric_limits<double>::infinity();
  s.relative_momentum_drift = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json j = written(s, "integers.json");
  EXPECT_EQ(j["particles"].get<std::int64_t>(), 9'007'199'254'740'993);
  EXPECT_TRUE(j["steps"].is_number_integer());
  EXPECT_TRUE(j["relative_energy_drift"].is_null());
  EXPECT_TRUE(j["relative_momentum_drift"].is_null());
}

// Every key, in its order, one top-level key a line ("  \"key\": "), the file ending in
// "}\n"; active_terms.pressure is always true; the derived figures follow from the fields.
TEST(RunSummary, KeysInTheirOrder) {
  RunSummary s;
  s.particles = 4;
  s.peak_resident_bytes = 1000;
  s.particle_steps_per_second = 2e6;
  s.terms.walls = true;
  const fs::path path = fresh_file("keys.json");
  write_run_summary(path, s);
  const std::string text = read_text(path);
  const auto j = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& item : j.items())
    keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"status",
                                            "message",
                                            "scene",
                                            "scene_file",
                                            "particles",
                                            "total_mass",
                                            "steps",
                                            "time",
                                            "t_end",
                                            "last_dt",
                                            "wall_seconds",
                                            "particle_steps_per_second",
                                            "ns_per_particle_step",
                                            "peak_resident_bytes",
                                            "peak_resident_bytes_per_particle",
                                            "threads",
                                            "adaptive_threads",
                                            "threads_at_end",
                                            "thread_changes",
                                            "pair_sweeps",
                                            "force_evaluations",
                                            "steps_with_force_violations",
                                            "relative_energy_drift",
                                            "relative_momentum_drift",
                                            "momentum_conserved",
                                            "momentum_note",
                                            "fps",
                                            "frames",
                                            "active_terms",
                                            "scene_toml"}));
  for (const auto& key : keys)
    EXPECT_NE(text.find("\n  \"" + key + "\": "), std::string::npos) << key;
  EXPECT_EQ(text.substr(text.size() - 2), "}\n");
  std::vector<std::string> terms;
  for (const auto& item : j["active_terms"].items())
    terms.push_back(item.key());
  EXPECT_EQ(terms,
            (std::vector<std::string>{"pressure", "artificial_viscosity", "laminar_viscosity",
                                      "continuity_density", "adaptive_time_step", "walls",
                                      "gravity", "particle_shifting"}));
  EXPECT_EQ(j["active_terms"]["pressure"], true);
  EXPECT_EQ(j["active_terms"]["walls"], true);
  EXPECT_EQ(j["active_terms"]["gravity"], false);
  EXPECT_EQ(j["status"], "running");
  EXPECT_DOUBLE_EQ(j["ns_per_particle_step"].get<double>(), 500.0);
  EXPECT_DOUBLE_EQ(j["peak_resident_bytes_per_particle"].get<double>(), 250.0);
}

}  // namespace
}  // namespace sph::io

// The checkpoint file (src/io/checkpoint.hpp): what is written reads back field for field,
// and a truncated, corrupt, other-version or malformed file is refused with a message
// naming what is wrong, never half-loaded. Also the CSV continuation a resume relies on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/diagnostics_csv.hpp"
#include "io/io_error.hpp"

namespace sph::io {
namespace {

namespace fs = std::filesystem;

Checkpoint sample() {
  Checkpoint c;
  c.scene_toml = "name = \"sample\"\n";
  c.scene_name = "sample";
  c.scene_file = "/scenes/sample.toml";
  c.smoothing_length = 0.026;
  Particles& p = c.state.particles;
  p.resize(5);
  for (std::size_t i = 0; i < 5; ++i) {
    p.x[i] = 0.1 * static_cast<double>(i) + 1e-17;
    p.y[i] = 0.3;
    p.vx[i] = -1.0 / 3.0;
    p.vy[i] = 2.5;
    p.ax[i] = 1e-300;
    p.ay[i] = -7.0;
    p.mass[i] = 4e-4;
    p.density[i] = 1.0001;
    p.pressure[i] = 100.01;
    p.density_rate[i] = -0.5;
    p.id[i] = static_cast<std::uint32_t>(4 - i);
    p.kind[i] = i == 4 ? ParticleKind::wall : ParticleKind::fluid;
  }
  c.state.time = 0.1;
  c.state.steps = 42;
  c.state.last_dt = 0.0025;
  c.state.dissipated_energy = 1e-6;
  c.state.heating_rate = 3e-5;
  c.state.force_evaluations = 43;
  c.state.last_force_violations = 1;
  c.state.steps_with_violations = 2;
  c.initial.total_energy = 12.5;
  c.initial.max_speed = 1.0;
  c.momentum_scale = 0.75;
  c.wall_seconds = 3.5;
  c.settings.render = false;
  c.settings.max_steps = 100;
  c.settings.checkpoint_every = 0.05;
  c.settings.vtk_every = 10;
  c.outputs.csv_rows = 43;
  c.outputs.last_csv_step = 42;
  c.outputs.frames = 4;
  c.outputs.frame_schedule = 4;
  c.outputs.last_frame_time = 0.1;
  c.outputs.has_color_range = true;
  c.outputs.color_min = 0.0;
  c.outputs.color_max = 1.1;
  c.outputs.vtk = {{0, 0.0}, {10, 0.025}, {20, 0.05}};
  return c;
}

TEST(Checkpoint, RoundTripKeepsEveryField) {
  const Checkpoint c = sample();
  const std::string bytes = encode_checkpoint(c);
  const Checkpoint d = decode_checkpoint(bytes, "x");
  EXPECT_EQ(d.scene_toml, c.scene_toml);
  EXPECT_EQ(d.scene_name, c.scene_name);
  EXPECT_EQ(d.scene_file, c.scene_file);
  EXPECT_EQ(d.smoothing_length, c.smoothing_length);
  const Particles& p = c.state.particles;
  const Particles& q = d.state.particles;
  EXPECT_EQ(q.x, p.x);
  EXPECT_EQ(q.vx, p.vx);
  EXPECT_EQ(q.ax, p.ax);
  EXPECT_EQ(q.density_rate, p.density_rate);
  EXPECT_EQ(q.id, p.id);
  EXPECT_EQ(q.kind, p.kind);
  EXPECT_EQ(d.state.time, c.state.time);
  EXPECT_EQ(d.state.steps, c.state.steps);
  EXPECT_EQ(d.state.heating_rate, c.state.heating_rate);
  EXPECT_EQ(d.state.steps_with_violations, c.state.steps_with_violations);
  EXPECT_EQ(d.initial.total_energy, c.initial.total_energy);
  EXPECT_EQ(d.momentum_scale, c.momentum_scale);
  EXPECT_EQ(d.settings.max_steps, c.settings.max_steps);
  EXPECT_EQ(d.settings.vtk_every, c.settings.vtk_every);
  EXPECT_EQ(d.outputs.csv_rows, c.outputs.csv_rows);
  EXPECT_EQ(d.outputs.frames, c.outputs.frames);
  EXPECT_EQ(d.outputs.color_max, c.outputs.color_max);
  ASSERT_EQ(d.outputs.vtk.size(), 3u);
  EXPECT_EQ(d.outputs.vtk[2].step, 20);
  // The same state encodes to the same bytes.
  EXPECT_EQ(encode_checkpoint(d), bytes);
}

/// The double fields of Diagnostics (its other two are the step and the violation count).
constexpr double Diagnostics::*kDiagnosticsFields[] = {&Diagnostics::time,
                                                       &Diagnostics::dt,
                                                       &Diagnostics::kinetic_energy,
                                                       &Diagnostics::internal_energy,
                                                       &Diagnostics::dissipated_energy,
                                                       &Diagnostics::total_energy,
                                                       &Diagnostics::momentum_x,
                                                       &Diagnostics::momentum_y,
                                                       &Diagnostics::density_min,
                                                       &Diagnostics::density_max,
                                                       &Diagnostics::density_mean,
                                                       &Diagnostics::max_speed,
                                                       &Diagnostics::wall_energy,
                                                       &Diagnostics::gravity_energy};

/// Every field of two Diagnostics, bit for bit (the checkpoint's initial diagnostics).
void expect_same_diagnostics(const Diagnostics& a, const Diagnostics& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.dt_force_violations, b.dt_force_violations);
  for (std::size_t k = 0; k < std::size(kDiagnosticsFields); ++k)
    EXPECT_EQ(a.*kDiagnosticsFields[k], b.*kDiagnosticsFields[k]) << "diagnostics field " << k;
}

// A resumed run continues bit for bit only if every field comes back as it was written:
// each particle array (for_each_particle_field, every particle its own value), every
// counter and energy of the state, the initial diagnostics, the settings and the outputs,
// compared exactly (a checkpoint stores the bits).
TEST(Checkpoint, RoundTripKeepsEveryFieldOfEveryKind) {
  Checkpoint c = sample();
  Particles& p = c.state.particles;
  double offset = 0.0;
  for_each_particle_field([&](const auto& field) {
    auto& values = p.*field.member;
    using Element = typename std::decay_t<decltype(field)>::Element;
    if constexpr (std::is_same_v<Element, double>) {
      for (double& v : values)  // a value per particle and field, none repeated (a valid state)
        v += (offset += 1e-7) * (v != 0.0 ? v : 1.0);
    }
  });
  c.initial.dt_force_violations = 3;  // a step-0 row (step 0, time 0), as a run writes
  for (std::size_t k = 1; k < std::size(kDiagnosticsFields); ++k)  // [0] is the time, 0
    c.initial.*kDiagnosticsFields[k] = 1.5 + static_cast<double>(k);
  const Checkpoint d = decode_checkpoint(encode_checkpoint(c), "x");
  for_each_particle_field([&](const auto& field) {
    EXPECT_EQ(d.state.particles.*field.member, p.*field.member) << field.name;
  });
  const SimulationState &s = c.state, &t = d.state;
  EXPECT_EQ(t.time, s.time);
  EXPECT_EQ(t.steps, s.steps);
  EXPECT_EQ(t.last_dt, s.last_dt);
  EXPECT_EQ(t.dissipated_energy, s.dissipated_energy);
  EXPECT_EQ(t.heating_rate, s.heating_rate);
  EXPECT_EQ(t.force_evaluations, s.force_evaluations);
  EXPECT_EQ(t.last_force_violations, s.last_force_violations);
  EXPECT_EQ(t.steps_with_violations, s.steps_with_violations);
  expect_same_diagnostics(d.initial, c.initial);
  EXPECT_EQ(d.momentum_scale, c.momentum_scale);
  EXPECT_EQ(d.wall_seconds, c.wall_seconds);
  EXPECT_EQ(d.settings.render, c.settings.render);
  EXPECT_EQ(d.settings.max_steps, c.settings.max_steps);
  EXPECT_EQ(d.settings.checkpoint_every, c.settings.checkpoint_every);
  EXPECT_EQ(d.settings.vtk_every, c.settings.vtk_every);
  EXPECT_EQ(d.outputs.csv_rows, c.outputs.csv_rows);
  EXPECT_EQ(d.outputs.last_csv_step, c.outputs.last_csv_step);
  EXPECT_EQ(d.outputs.frames, c.outputs.frames);
  EXPECT_EQ(d.outputs.frame_schedule, c.outputs.frame_schedule);
  EXPECT_EQ(d.outputs.last_frame_time, c.outputs.last_frame_time);
  EXPECT_EQ(d.outputs.has_color_range, c.outputs.has_color_range);
  EXPECT_EQ(d.outputs.color_min, c.outputs.color_min);
  EXPECT_EQ(d.outputs.color_max, c.outputs.color_max);
  ASSERT_EQ(d.outputs.vtk.size(), c.outputs.vtk.size());
  for (std::size_t k = 0; k < c.outputs.vtk.size(); ++k) {
    EXPECT_EQ(d.outputs.vtk[k].step, c.outputs.vtk[k].step);
    EXPECT_EQ(d.outputs.vtk[k].time, c.outputs.vtk[k].time);
  }
}

std::string refusal(const std::string& bytes) {
  try {
    decode_checkpoint(bytes, "ck.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Every proper prefix of the file is refused as truncated (or, shorter than the signature,
// as not a checkpoint).
TEST(Checkpoint, TruncatedFileIsRefused) {
  const std::string bytes = encode_checkpoint(sample());
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    const std::string message = refusal(bytes.substr(0, length));
    ASSERT_FALSE(message.empty()) << length;
    EXPECT_TRUE(message.find("truncated") != std::string::npos ||
                message.find("not an sph2d checkpoint") != std::string::npos)
        << length << ": " << message;
  }
}

// One flipped bit anywhere in the payload breaks the checksum; in the header it breaks the
// signature, version, byte order, size or checksum field.
TEST(Checkpoint, CorruptFileIsRefused) {
  const std::string bytes = encode_checkpoint(sample());
  for (std::size_t at = 0; at < bytes.size(); at += 7) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    EXPECT_FALSE(refusal(bad).empty()) << "byte " << at;
  }
  std::string flipped = bytes;
  flipped[kCheckpointHeaderSize + 40] ^= 1;
  EXPECT_NE(refusal(flipped).find("checksum mismatch"), std::string::npos) << refusal(flipped);
  EXPECT_NE(refusal(bytes + "x").find("after the announced end"), std::string::npos);
  EXPECT_NE(refusal("PK\x03\x04 a zip file, not a checkpoint at all").find("not an sph2d"),
            std::string::npos);
}

TEST(Checkpoint, OtherVersionIsRefused) {
  std::string bytes = encode_checkpoint(sample());
  const std::uint32_t version = kCheckpointVersion + 1;
  std::memcpy(bytes.data() + 8, &version, sizeof version);
  const std::string message = refusal(bytes);
  EXPECT_NE(message.find("format version " + std::to_string(version)), std::string::npos)
      << message;
  EXPECT_NE(message.find("reads version " + std::to_string(kCheckpointVersion)), std::string::npos);
}

// A well-formed file (checksum right) whose fields no run writes is refused as malformed.
TEST(Checkpoint, MalformedFieldsAreRefused) {
  const auto reencoded = [](auto damage) {
    Checkpoint c = sample();
    damage(c);
    return encode_checkpoint(c);
  };
  EXPECT_NE(
      refusal(reencoded([](Checkpoint& c) { c.state.particles.vy.pop_back(); })).find("malformed"),
      std::string::npos);
  EXPECT_NE(refusal(reencoded([](Checkpoint& c) { c.outputs.csv_rows = 0; })).find("malformed"),
            std::string::npos);
  EXPECT_NE(refusal(reencoded([](Checkpoint& c) { c.smoothing_length = -1.0; })).find("malformed"),
            std::string::npos);
  EXPECT_NE(refusal(reencoded([](Checkpoint& c) { c.scene_toml.clear(); })).find("malformed"),
            std::string::npos);
}

// What encode_checkpoint writes, decode_checkpoint reads: each string's bound is the same on
// both sides (a scene file path of 4097 bytes was written, and refused by --resume); the
// writer refuses a longer one instead of writing a checkpoint no resume can read.
TEST(Checkpoint, StringBoundsAreTheSameOnWriteAndRead) {
  Checkpoint at_limit = sample();
  at_limit.scene_file = "/" + std::string(kCheckpointMaxPathBytes - 1, 'p');
  at_limit.scene_name = std::string(kCheckpointMaxNameBytes, 'n');
  const Checkpoint back = decode_checkpoint(encode_checkpoint(at_limit), "at_limit.bin");
  EXPECT_EQ(back.scene_file, at_limit.scene_file);
  EXPECT_EQ(back.scene_name, at_limit.scene_name);
  for (const auto& lengthen : std::vector<void (*)(Checkpoint&)>{
           [](Checkpoint& c) { c.scene_file += "p"; }, [](Checkpoint& c) { c.scene_name += "n"; },
           [](Checkpoint& c) { c.scene_toml.resize(kCheckpointMaxSceneBytes + 1, '#'); }}) {
    Checkpoint over = at_limit;
    lengthen(over);
    EXPECT_THROW((void)encode_checkpoint(over), std::length_error);
  }
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SPH_BINARY_DIR) / "checkpoint_test_out";
  fs::create_directories(dir);
  fs::remove(dir / name);
  return dir / name;
}

TEST(Checkpoint, WrittenAtomicallyAndReadBack) {
  const fs::path path = scratch("checkpoint.bin");
  write_checkpoint(path, sample());
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  EXPECT_EQ(read_checkpoint(path).state.steps, 42);
  EXPECT_THROW(read_checkpoint(scratch("missing.bin")), InputError);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Continuing a CSV keeps the header and the checkpoint's rows, drops what came after, and
// refuses (changing nothing) a file that does not hold the rows the checkpoint counts.
TEST(DiagnosticsCsvResume, KeepsTheCheckpointsRowsAndDropsTheRest) {
  const fs::path path = scratch("diagnostics.csv");
  {
    DiagnosticsCsv csv(path);
    for (int step = 0; step < 6; ++step) {
      Diagnostics d;
      d.step = step;
      csv.write(d);
    }
  }
  const std::string full = read_text(path);
  EXPECT_THROW(DiagnosticsCsv(path, 7, 6), InputError);  // more rows than the file has
  EXPECT_THROW(DiagnosticsCsv(path, 3, 5), InputError);  // row 3 is step 2, not 5
  EXPECT_EQ(read_text(path), full);
  {
    DiagnosticsCsv csv(path, 3, 2);
    EXPECT_EQ(csv.rows(), 3);
    Diagnostics d;
    d.step = 3;
    csv.write(d);
  }
  const std::string text = read_text(path);
  EXPECT_EQ(text.substr(0, text.rfind("\n3,")), full.substr(0, full.find("\n3,")));
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 5);  // header + steps 0..3
}

// Each CSV column holds the Diagnostics field its header names: a row of distinct values
// read back by header name gives every field exactly (std::to_chars' shortest text reads
// back to the same double), so a swapped or shifted column shows.
TEST(DiagnosticsCsv, EveryColumnIsTheFieldItsHeaderNames) {
  const fs::path path = scratch("columns.csv");
  Diagnostics d;
  d.step = 7;
  d.dt_force_violations = 11;
  const std::pair<const char*, double Diagnostics::*> columns[] = {
      {"time", &Diagnostics::time},
      {"dt", &Diagnostics::dt},
      {"kinetic_energy", &Diagnostics::kinetic_energy},
      {"internal_energy", &Diagnostics::internal_energy},
      {"dissipated_energy", &Diagnostics::dissipated_energy},
      {"total_energy", &Diagnostics::total_energy},
      {"momentum_x", &Diagnostics::momentum_x},
      {"momentum_y", &Diagnostics::momentum_y},
      {"density_min", &Diagnostics::density_min},
      {"density_max", &Diagnostics::density_max},
      {"density_mean", &Diagnostics::density_mean},
      {"max_speed", &Diagnostics::max_speed},
      {"wall_energy", &Diagnostics::wall_energy},
      {"gravity_energy", &Diagnostics::gravity_energy}};
  for (std::size_t k = 0; k < std::size(columns); ++k)
    d.*columns[k].second = 0.1 + static_cast<double>(k) / 3.0;
  {
    DiagnosticsCsv csv(path);
    csv.write(d);
  }
  std::istringstream text(read_text(path));
  std::string header, row;
  ASSERT_TRUE(std::getline(text, header));
  ASSERT_TRUE(std::getline(text, row));
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');)
      cells.push_back(cell);
    return cells;
  };
  const std::vector<std::string> names = split(header), cells = split(row);
  ASSERT_EQ(cells.size(), names.size());
  auto cell = [&](const std::string& name) -> std::string {
    const auto at = std::find(names.begin(), names.end(), name);
    if (at == names.end()) return "missing";
    return cells[static_cast<std::size_t>(at - names.begin())];
  };
  EXPECT_EQ(cell("step"), "7");
  EXPECT_EQ(cell("dt_force_violations"), "11");
  for (const auto& [name, field] : columns)
    EXPECT_EQ(std::strtod(cell(name).c_str(), nullptr), d.*field) << name;
  EXPECT_EQ(names.size(), std::size(columns) + 2);  // no column without its field
}

}  // namespace
}  // namespace sph::io

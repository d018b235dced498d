// Hostile checkpoints (src/io/checkpoint.hpp): a file is validated as strictly as a scene,
// assuming it was crafted (its FNV-1a checksum recomputed). A corpus made from a real
// checkpoint, each entry with one field corrupted, is refused with an InputError naming
// what is wrong, never a crash (the sanitizer pass runs it under ASan/UBSan). Also the
// binding of a checkpoint to its run (read_run_checkpoint) and the removal of the
// temporaries an interruption leaves.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core_fixtures.hpp"
#include "io/checkpoint.hpp"
#include "io/io_error.hpp"
#include "io/run_summary.hpp"

namespace sph::io {
namespace {

namespace fs = std::filesystem;

/// A checkpoint as a run writes it: a periodic lattice after 5 leapfrog steps.
Checkpoint real_checkpoint() {
  const testing::State s = sph::testing::lattice_state(1.0, 1.0, 0.1, testing::taylor_green);
  Simulation sim(s.params, s.particles);
  Checkpoint c;
  c.scene_toml = "name = \"hostile\"\n[domain]\nwidth = 1.0\n";
  c.scene_name = "hostile";
  c.scene_file = "/scenes/hostile.toml";
  c.smoothing_length = s.params.smoothing_length;
  c.initial = sim.diagnostics();
  for (int k = 0; k < 5; ++k)
    EXPECT_EQ(sim.step(), StepStatus::ok);
  c.state = sim.state();
  c.momentum_scale = 1.0;
  c.wall_seconds = 0.25;
  c.settings.max_steps = 10;
  c.outputs.csv_rows = 6;
  c.outputs.last_csv_step = 5;
  c.outputs.frames = 2;
  c.outputs.frame_schedule = 2;
  c.outputs.last_frame_time = c.state.time;
  c.outputs.vtk = {{0, 0.0}, {5, c.state.time}};
  return c;
}

/// The file's payload checksum (and size) recomputed after a change: what a crafted file has.
std::string with_checksum(std::string bytes) {
  const std::string_view payload = std::string_view(bytes).substr(kCheckpointHeaderSize);
  const std::uint64_t size = payload.size(), checksum = fnv1a64(payload);
  std::memcpy(bytes.data() + 16, &size, sizeof size);
  std::memcpy(bytes.data() + 24, &checksum, sizeof checksum);
  return bytes;
}

template <class T>
std::string overwritten(std::string bytes, std::size_t at, T value) {
  std::memcpy(bytes.data() + at, &value, sizeof value);
  return with_checksum(std::move(bytes));
}

/// The file offsets of a few fields of `c`'s encoding (the layout in checkpoint.hpp).
struct Offsets {
  std::size_t scene_toml, scene_hash, particle_count, x_length, vtk_count;
  explicit Offsets(const Checkpoint& c) {
    scene_toml = kCheckpointHeaderSize;
    scene_hash = scene_toml + 8 + c.scene_toml.size();
    const std::size_t name = scene_hash + 8;
    const std::size_t file = name + 8 + c.scene_name.size();
    particle_count = file + 8 + c.scene_file.size() + 8 + 8 * 8;
    x_length = particle_count + 8;
    vtk_count = encode_checkpoint(c).size() - 16 * c.outputs.vtk.size() - 8;
  }
};

std::string refusal(const std::string& bytes) {
  try {
    decode_checkpoint(bytes, "ck.bin");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct Hostile {
  std::string name;
  std::string bytes;
  std::string expected;  ///< part of the message
};

/// The corpus: one damaged field each, checksum recomputed.
std::vector<Hostile> hostile_corpus() {
  const Checkpoint good = real_checkpoint();
  const std::string bytes = encode_checkpoint(good);
  const Offsets at(good);
  std::vector<Hostile> corpus;
  const auto field = [&](std::string name, const std::function<void(Checkpoint&)>& damage,
                         std::string expected) {
    Checkpoint c = good;
    damage(c);
    corpus.push_back({std::move(name), encode_checkpoint(c), std::move(expected)});
  };
  const auto raw = [&](std::string name, std::string damaged, std::string expected) {
    corpus.push_back({std::move(name), std::move(damaged), std::move(expected)});
  };
  const std::uint64_t huge = std::uint64_t{1} << 62;
  raw("scene length past the end", overwritten(bytes, at.scene_toml, huge), "claims more bytes");
  raw("scene hash", overwritten(bytes, at.scene_hash, fnv1a64(good.scene_toml) + 1),
      "scene_hash does not match");
  raw("particle count", overwritten(bytes, at.particle_count, huge), "particle count");
  raw("array length past the end", overwritten(bytes, at.x_length, huge), "claims more bytes");
  raw("array length", overwritten(bytes, at.x_length, std::uint64_t{3}), "x has a length");
  raw("vtk count past the end", overwritten(bytes, at.vtk_count, huge), "claims more bytes");
  raw("bytes left over", with_checksum(bytes + "x"), "left over");
  const double tiny_h = 1e-5;
  field(
      "tiny smoothing length", [&](Checkpoint& c) { c.smoothing_length = tiny_h; }, "spacings");
  field(
      "huge smoothing length", [](Checkpoint& c) { c.smoothing_length = 1e300; }, "spacings");
  field(
      "negative smoothing length", [](Checkpoint& c) { c.smoothing_length = -1.0; }, "positive");
  {
    // A name longer than the reader takes, crafted (encode_checkpoint refuses to write one):
    // the length of a name at the limit raised to 5000, the fields after it read as its rest.
    Checkpoint c = good;
    c.scene_name.assign(kCheckpointMaxNameBytes, 'n');
    raw("long scene name",
        overwritten(encode_checkpoint(c), at.scene_hash + 8, std::uint64_t{5000}), "longer than");
  }
  field(
      "no scene name", [](Checkpoint& c) { c.scene_name.clear(); }, "no scene name");
  field(
      "no scene", [](Checkpoint& c) { c.scene_toml.clear(); }, "no scene");
  field(
      "no particles", [](Checkpoint& c) { c.state.particles = Particles(); }, "no particles");
  field(
      "duplicate id", [](Checkpoint& c) { c.state.particles.id[0] = c.state.particles.id[1]; },
      "permutation");
  field(
      "id out of range", [](Checkpoint& c) { c.state.particles.id[0] = 1u << 30; }, "permutation");
  field(
      "unknown kind", [](Checkpoint& c) { c.state.particles.kind[2] = ParticleKind{7}; },
      "unknown particle kind");
  field(
      "only walls",
      [](Checkpoint& c) {
        for (auto& k : c.state.particles.kind)
          k = ParticleKind::wall;
      },
      "no fluid");
  field(
      "zero mass", [](Checkpoint& c) { c.state.particles.mass[4] = 0.0; }, "not positive");
  field(
      "NaN density", [](Checkpoint& c) { c.state.particles.density[3] = std::nan(""); },
      "non-finite density");
  field(
      "infinite velocity", [](Checkpoint& c) { c.state.particles.vx[1] = 1.0 / 0.0; },
      "non-finite vx");
  field(
      "negative time", [](Checkpoint& c) { c.state.time = -1.0; }, "disagree");
  field(
      "steps without time", [](Checkpoint& c) { c.state.steps = 0; }, "disagree");
  field(
      "negative steps", [](Checkpoint& c) { c.state.steps = -3; }, "disagree");
  field(
      "last dt over time", [](Checkpoint& c) { c.state.last_dt = 2.0 * c.state.time; }, "disagree");
  field(
      "evaluations", [](Checkpoint& c) { c.state.force_evaluations = 1000; }, "evaluations");
  field(
      "huge steps", [](Checkpoint& c) { c.state.steps = std::numeric_limits<std::int64_t>::max(); },
      "evaluations");
  field(
      "violations", [](Checkpoint& c) { c.state.last_force_violations = 1 << 20; }, "violations");
  field(
      "violation steps", [](Checkpoint& c) { c.state.steps_with_violations = 6; }, "violations");
  field(
      "NaN heating", [](Checkpoint& c) { c.state.heating_rate = std::nan(""); }, "energy");
  field(
      "initial row", [](Checkpoint& c) { c.initial.step = 3; }, "step-0 row");
  field(
      "initial energy", [](Checkpoint& c) { c.initial.total_energy = 1.0 / 0.0; },
      "initial diagnostics");
  field(
      "momentum scale", [](Checkpoint& c) { c.momentum_scale = 0.0; }, "momentum scale");
  field(
      "wall time", [](Checkpoint& c) { c.wall_seconds = -1.0; }, "wall time");
  field(
      "max steps", [](Checkpoint& c) { c.settings.max_steps = -5; }, "settings");
  field(
      "checkpoint interval", [](Checkpoint& c) { c.settings.checkpoint_every = 1.0 / 0.0; },
      "settings");
  field(
      "csv rows", [](Checkpoint& c) { c.outputs.csv_rows = 7; }, "counters");
  field(
      "frames", [](Checkpoint& c) { c.outputs.frames = std::int64_t{1} << 40; }, "counters");
  field(
      "frame time", [](Checkpoint& c) { c.outputs.last_frame_time = 1e9; }, "frame time");
  field(
      "colour range",
      [](Checkpoint& c) {
        c.outputs.has_color_range = true;
        c.outputs.color_min = 1.0;
        c.outputs.color_max = 0.5;
      },
      "colour range");
  field(
      "vtk order", [](Checkpoint& c) { std::swap(c.outputs.vtk[0], c.outputs.vtk[1]); },
      "vtk step");
  field(
      "vtk step", [](Checkpoint& c) { c.outputs.vtk[1].step = 99; }, "vtk step");
  field(
      "vtk count", [](Checkpoint& c) { c.outputs.vtk.resize(7); }, "more vtk steps");
  return corpus;
}

TEST(HostileCheckpoint, RealCheckpointIsAccepted) {
  const Checkpoint c = real_checkpoint();
  EXPECT_EQ(refusal(encode_checkpoint(c)), "");
  EXPECT_EQ(decode_checkpoint(encode_checkpoint(c), "ck.bin").state.steps, 5);
}

TEST(HostileCheckpoint, EveryCorruptedFieldIsRefusedByName) {
  const std::vector<Hostile> corpus = hostile_corpus();
  EXPECT_GE(corpus.size(), 40u);
  for (const Hostile& h : corpus) {
    const std::string message = refusal(h.bytes);
    EXPECT_NE(message.find("ck.bin: "), std::string::npos) << h.name << ": " << message;
    EXPECT_NE(message.find(h.expected), std::string::npos) << h.name << ": " << message;
  }
}

// Every single byte of the payload set to 0xff, checksum recomputed: refused or accepted,
// never a crash; the particle data may take any finite value, so some are accepted.
TEST(HostileCheckpoint, EveryByteOverwrittenIsRefusedOrAcceptedWithoutACrash) {
  const std::string bytes = encode_checkpoint(real_checkpoint());
  int refused = 0;
  for (std::size_t at = kCheckpointHeaderSize; at < bytes.size(); ++at) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(0xff);
    refused += refusal(with_checksum(bad)).empty() ? 0 : 1;
  }
  EXPECT_GT(refused, 0);
}

fs::path run_folder(const std::string& name) {
  const fs::path dir = fs::path(SPH_BINARY_DIR) / "checkpoint_hostile_test_out" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_summary(const fs::path& dir, const std::string& scene, const std::string& toml) {
  RunSummary s;
  s.scene_name = scene;
  s.scene_toml = toml;
  write_run_summary(dir / "run.json", s);
}

std::string run_refusal(const fs::path& dir) {
  try {
    read_run_checkpoint(dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A checkpoint resumes only in its own run's folder: run.json must name the same scene and
// the same resolved scene; a foreign one (same row count, other scene) is refused.
TEST(HostileCheckpoint, ForeignCheckpointIsRefused) {
  const Checkpoint c = real_checkpoint();
  const fs::path dir = run_folder("foreign");
  write_checkpoint(dir / "checkpoint.bin", c);
  EXPECT_NE(run_refusal(dir).find("cannot read"), std::string::npos) << run_refusal(dir);
  write_summary(dir, c.scene_name, c.scene_toml);
  EXPECT_EQ(run_refusal(dir), "");
  EXPECT_EQ(read_run_checkpoint(dir).state.steps, 5);
  write_summary(dir, "shear_layer", c.scene_toml);
  EXPECT_NE(run_refusal(dir).find("of scene \"shear_layer\""), std::string::npos)
      << run_refusal(dir);
  write_summary(dir, c.scene_name, c.scene_toml + "[time]\nt_end = 2.0\n");
  EXPECT_NE(run_refusal(dir).find("resolved scene differs"), std::string::npos) << run_refusal(dir);
  std::ofstream(dir / "run.json") << "{\"scene\": 3";
  EXPECT_NE(run_refusal(dir).find("not a run summary"), std::string::npos) << run_refusal(dir);
  std::ofstream(dir / "run.json") << "[1, 2]";
  EXPECT_NE(run_refusal(dir).find("not a run summary"), std::string::npos) << run_refusal(dir);
}

// The temporaries of atomic writes an interruption (SIGKILL) left are removed on resume,
// only those names (temporaries of the run's own files: a user's notes.tmp stays), only
// inside the run's folder and its output folders.
TEST(HostileCheckpoint, DiscardRemovesLeftTemporariesOnly) {
  const fs::path dir = run_folder("temporaries");
  const fs::path outside = dir.parent_path() / "outside.png.tmp-1-0";
  std::ofstream(outside) << "x";
  const std::vector<std::string> doomed = {"frames/.frame_000003.png.tmp-4242-0",
                                           "frames/frame_000001.png.tmp",
                                           "particles/particles_000010.csv.tmp",
                                           "vtk/particles_000005.vtp.tmp",
                                           "run.json.tmp",
                                           "checkpoint.bin.tmp",
                                           ".run.json.tmp-17-2",
                                           ".particles.pvd.tmp-1-1",
                                           ".partial-Ab12Cd34.mp4"};
  const std::vector<std::string> kept = {"frames/frame_000001.png",
                                         "notes.tmpl",
                                         "data.tmp-",
                                         ".tmp",
                                         "template.tmpfile",
                                         "diagnostics.csv",
                                         "particles/particles_000000.csv",
                                         "frames/.hidden",
                                         "notes.tmp",
                                         "vtk/.notes.txt.tmp-1-1",
                                         "frames/sketch.png.tmp"};
  for (const char* folder : {"frames", "particles", "vtk", "keep.tmp"})
    fs::create_directories(dir / folder);
  for (const auto& name : doomed)
    std::ofstream(dir / name) << "x";
  for (const auto& name : kept)
    std::ofstream(dir / name) << "x";
  OutputProgress outputs;
  outputs.frames = 2;
  discard_outputs_after(dir, 5, outputs, 0);
  for (const auto& name : doomed)
    EXPECT_FALSE(fs::exists(dir / name)) << name;
  for (const auto& name : kept)
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  EXPECT_TRUE(fs::is_directory(dir / "keep.tmp"));
  EXPECT_TRUE(fs::exists(outside));
  fs::remove(outside);
}

}  // namespace
}  // namespace sph::io

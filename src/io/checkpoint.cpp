#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "io/io_error.hpp"
#include "io/run_folder.hpp"
#include "sph/neighbor_grid.hpp"

namespace sph::io {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'S', 'P', 'H', '2', 'D', 'C', 'K', 'P'};
constexpr std::uint32_t kByteOrderMarker = 0x01020304;

constexpr std::uint64_t kMaxSceneBytes = kCheckpointMaxSceneBytes;
constexpr std::uint64_t kMaxNameBytes = kCheckpointMaxNameBytes;
constexpr std::uint64_t kMaxPathBytes = kCheckpointMaxPathBytes;

/// The payload's writing side of visit_checkpoint().
class Writer {
 public:
  template <class T>
  void value(const char*, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void flag(const char* field, const bool& b) { value<std::uint8_t>(field, b ? 1 : 0); }
  /// Refuses what Reader::text would refuse: nothing is written that cannot be read back.
  void text(const char* field, const std::string& s, std::uint64_t most) {
    if (s.size() > most) {
      throw std::length_error(std::string("checkpoint: ") + field + " is " +
                              std::to_string(s.size()) + " bytes, more than the " +
                              std::to_string(most) + " a checkpoint reads back");
    }
    value<std::uint64_t>(field, s.size());
    bytes_.append(s);
  }
  /// The number of elements of `v` (whose elements follow, field by field).
  template <class T>
  void sequence(const char* field, const std::vector<T>& v, std::size_t) {
    value<std::uint64_t>(field, v.size());
  }
  template <class T>
  void array(const char* field, const std::vector<T>& v, std::uint64_t) {
    value<std::uint64_t>(field, v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  /// A value derived from what came before, stored to be checked on reading.
  void derived(const char* field, std::uint64_t v) { value(field, v); }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

/// The payload's reading side of visit_checkpoint(): bounds-checked, and every length read
/// is checked against the bytes left before anything is allocated. Any overrun is a
/// malformed file.
class Reader {
 public:
  Reader(std::string_view bytes, const fs::path& origin) : bytes_(bytes), origin_(origin) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(origin_, "malformed checkpoint: " + what);
  }
  template <class T>
  void value(const char* field, T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (bytes_.size() - at_ < sizeof(T)) fail(std::string("payload ends inside ") + field);
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  void flag(const char* field, bool& b) {
    std::uint8_t v = 0;
    value(field, v);
    if (v > 1) fail(std::string(field) + " is neither 0 nor 1");
    b = v == 1;
  }
  void text(const char* field, std::string& s, std::uint64_t most) {
    const std::uint64_t n = length(field, 1);
    if (n > most) fail(std::string(field) + " is longer than " + std::to_string(most) + " bytes");
    s.assign(bytes_.substr(at_, n));
    at_ += n;
  }
  template <class T>
  void sequence(const char* field, std::vector<T>& v, std::size_t bytes_each) {
    v.resize(length(field, bytes_each));
  }
  template <class T>
  void array(const char* field, std::vector<T>& v, std::uint64_t expected) {
    const std::uint64_t n = length(field, sizeof(T));
    if (n != expected) fail(std::string(field) + " has a length other than the particle count");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  void derived(const char* field, std::uint64_t expected) {
    std::uint64_t v = 0;
    value(field, v);
    if (v != expected) fail(std::string(field) + " does not match the data it was derived from");
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::uint64_t length(const char* field, std::size_t element_size) {
    std::uint64_t n = 0;
    value(field, n);
    if (n > (bytes_.size() - at_) / element_size) {
      fail(std::string(field) + " claims more bytes than the payload holds");
    }
    return n;
  }
  std::string_view bytes_;
  fs::path origin_;
  std::size_t at_ = 0;
};

/// Every field of Diagnostics, for Writer and Reader alike (a field added there belongs here).
template <class Archive, class D>
void visit_diagnostics(Archive& a, D& d) {
  a.value("initial.step", d.step);
  for (auto* v : {&d.time, &d.dt, &d.kinetic_energy, &d.internal_energy, &d.dissipated_energy,
                  &d.total_energy, &d.momentum_x, &d.momentum_y, &d.density_min, &d.density_max,
                  &d.density_mean, &d.max_speed, &d.wall_energy, &d.gravity_energy}) {
    a.value("initial diagnostics", *v);
  }
  a.value("initial.dt_force_violations", d.dt_force_violations);
}

/// The payload, field by field, in file order: one description that Writer writes and Reader
/// reads (C is Checkpoint or const Checkpoint).
template <class Archive, class C>
void visit_checkpoint(Archive& a, C& c) {
  a.text("scene_toml", c.scene_toml, kMaxSceneBytes);
  a.derived("scene_hash", fnv1a64(c.scene_toml));
  a.text("scene_name", c.scene_name, kMaxNameBytes);
  a.text("scene_file", c.scene_file, kMaxPathBytes);
  a.value("smoothing_length", c.smoothing_length);

  auto& s = c.state;
  a.value("time", s.time);
  a.value("steps", s.steps);
  a.value("last_dt", s.last_dt);
  a.value("dissipated_energy", s.dissipated_energy);
  a.value("heating_rate", s.heating_rate);
  a.value("force_evaluations", s.force_evaluations);
  a.value("last_force_violations", s.last_force_violations);
  a.value("steps_with_violations", s.steps_with_violations);
  std::uint64_t n = s.particles.size();
  a.value("particle count", n);
  for_each_particle_field(
      [&](const auto& field) { a.array(field.name, s.particles.*field.member, n); });

  visit_diagnostics(a, c.initial);
  a.value("momentum_scale", c.momentum_scale);
  a.value("wall_seconds", c.wall_seconds);

  a.flag("render", c.settings.render);
  a.value("max_steps", c.settings.max_steps);
  a.value("checkpoint_every", c.settings.checkpoint_every);
  a.value("vtk_every", c.settings.vtk_every);

  auto& o = c.outputs;
  a.value("csv_rows", o.csv_rows);
  a.value("last_csv_step", o.last_csv_step);
  a.value("frames", o.frames);
  a.value("frame_schedule", o.frame_schedule);
  a.value("last_frame_time", o.last_frame_time);
  a.flag("has_color_range", o.has_color_range);
  a.value("color_min", o.color_min);
  a.value("color_max", o.color_max);
  a.sequence("vtk steps", o.vtk, sizeof(std::int64_t) + sizeof(double));
  for (auto& v : o.vtk) {
    a.value("vtk step", v.step);
    a.value("vtk time", v.time);
  }
}

/// Throws the InputError of a checkpoint whose fields no run writes.
struct Refuse {
  const fs::path& origin;
  [[noreturn]] void operator()(const std::string& what) const {
    throw InputError(origin, "malformed checkpoint: " + what);
  }
};

bool finite(double v) {
  return std::isfinite(v);
}

/// The particles: known kinds, ids a permutation, every double finite, fluid masses and
/// densities positive, and h within (kMinHOverDx, kMaxHOverDx) of each fluid particle's
/// spacing sqrt(m / rho) (a run's h is 0.5 to 3 spacings; what lies far outside is no run's).
void validate_particles(const Checkpoint& c, const Refuse& fail) {
  constexpr double kMinHOverDx = 0.05, kMaxHOverDx = 20.0;
  const Particles& p = c.state.particles;
  const std::size_t n = p.size();
  if (n == 0) fail("no particles");
  if (n > std::numeric_limits<std::uint32_t>::max()) fail("more particles than ids");
  for_each_particle_field([&](const auto& field) {
    if constexpr (std::is_same_v<typename std::decay_t<decltype(field)>::Element, double>) {
      const auto& values = p.*field.member;
      if (!std::all_of(values.begin(), values.end(), finite)) {
        fail(std::string("non-finite ") + field.name);
      }
    }
  });
  std::vector<bool> seen(n, false);
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p.id[i] >= n || seen[p.id[i]]) fail("particle ids are not a permutation");
    seen[p.id[i]] = true;
    if (p.kind[i] == ParticleKind::wall) continue;
    if (p.kind[i] != ParticleKind::fluid) fail("unknown particle kind");
    ++fluid;
    if (!(p.mass[i] > 0.0) || !(p.density[i] > 0.0)) fail("fluid mass or density not positive");
    const double h_over_dx = c.smoothing_length / std::sqrt(p.mass[i] / p.density[i]);
    if (!(h_over_dx > kMinHOverDx && h_over_dx < kMaxHOverDx)) {
      fail("smoothing length " + std::to_string(c.smoothing_length) + " is " +
           std::to_string(h_over_dx) + " particle spacings sqrt(m / rho)");
    }
  }
  if (fluid == 0) fail("no fluid particles");
  // The box holds the particles, and the grid of cells of about h over the box is bounded
  // (sph::kMaxGridCells): a smoothing length tiny against the particles' extent is no run's.
  const auto [x_min, x_max] = std::minmax_element(p.x.begin(), p.x.end());
  const auto [y_min, y_max] = std::minmax_element(p.y.begin(), p.y.end());
  const double cells =
      (*x_max - *x_min) / c.smoothing_length * ((*y_max - *y_min) / c.smoothing_length);
  if (!(cells <= static_cast<double>(kMaxGridCells))) {
    fail("smoothing length " + std::to_string(c.smoothing_length) + " gives more than " +
         std::to_string(kMaxGridCells) + " cells over the particles");
  }
}

/// The core's counters: times and steps consistent with each other.
void validate_state(const Checkpoint& c, const Refuse& fail) {
  const SimulationState& s = c.state;
  const auto n = static_cast<std::int64_t>(s.particles.size());
  if (!(c.smoothing_length > 0.0) || !finite(c.smoothing_length)) {
    fail("smoothing length is not a positive number");
  }
  if (s.steps < 0 || !(s.time >= 0.0) || !finite(s.time) || !(s.last_dt >= 0.0) ||
      !(s.last_dt <= s.time) || (s.steps == 0) != (s.time == 0.0) ||
      (s.steps == 0) != (s.last_dt == 0.0)) {
    fail("time, last dt and steps disagree");
  }
  // One evaluation at the start, then one or two per step.
  if (s.steps > (std::numeric_limits<std::int64_t>::max() - 1) / 2 ||
      s.force_evaluations < s.steps + 1 || s.force_evaluations > 2 * s.steps + 1) {
    fail("force evaluations disagree with the steps");
  }
  if (s.last_force_violations < 0 || s.last_force_violations > n || s.steps_with_violations < 0 ||
      s.steps_with_violations > s.steps) {
    fail("force-bound violations out of range");
  }
  if (!finite(s.dissipated_energy) || !finite(s.heating_rate)) fail("non-finite energy");
  const Diagnostics& d = c.initial;
  if (d.step != 0 || d.time != 0.0 || d.dt_force_violations < 0 || d.dt_force_violations > n) {
    fail("initial diagnostics are not a step-0 row");
  }
  for (const double v : {d.dt, d.kinetic_energy, d.internal_energy, d.dissipated_energy,
                         d.total_energy, d.momentum_x, d.momentum_y, d.density_min, d.density_max,
                         d.density_mean, d.max_speed, d.wall_energy, d.gravity_energy}) {
    if (!finite(v)) fail("non-finite initial diagnostics");
  }
  if (!(c.momentum_scale > 0.0) || !finite(c.momentum_scale) || !(c.wall_seconds >= 0.0) ||
      !finite(c.wall_seconds)) {
    fail("momentum scale or wall time out of range");
  }
}

/// The run's settings and how far its outputs had got.
void validate_outputs(const Checkpoint& c, const Refuse& fail) {
  const std::int64_t steps = c.state.steps;
  const RunSettings& r = c.settings;
  if (r.max_steps < -1 || r.vtk_every < 0 || !(r.checkpoint_every >= 0.0) ||
      !finite(r.checkpoint_every)) {
    fail("run settings out of range");
  }
  const OutputProgress& o = c.outputs;
  constexpr std::int64_t kMostFrames = std::numeric_limits<int>::max();
  if (o.csv_rows < 1 || o.csv_rows > steps + 1 || o.last_csv_step < 0 || o.last_csv_step > steps ||
      o.frames < 0 || o.frame_schedule < 0 || o.frames > kMostFrames ||
      o.frame_schedule > kMostFrames) {
    fail("counters out of range");
  }
  if (!(o.last_frame_time == -1.0 ||
        (o.last_frame_time >= 0.0 && o.last_frame_time <= c.state.time))) {
    fail("last frame time out of range");
  }
  if (!finite(o.color_min) || !finite(o.color_max) ||
      (o.has_color_range && !(o.color_min < o.color_max))) {
    fail("colour range out of range");
  }
  if (o.vtk.size() > static_cast<std::uint64_t>(steps) + 1) fail("more vtk steps than steps");
  for (std::size_t k = 0; k < o.vtk.size(); ++k) {
    const VtkStep& v = o.vtk[k];
    if (v.step < 0 || v.step > steps || !(v.time >= 0.0 && v.time <= c.state.time) ||
        (k > 0 && !(v.step > o.vtk[k - 1].step))) {
      fail("vtk step out of range");
    }
  }
}

/// A checkpoint is checked as strictly as a scene: every field range-checked, assuming a
/// crafted file (the checksum is no integrity check).
void validate_checkpoint(const Checkpoint& c, const Refuse& fail) {
  if (c.scene_toml.empty()) fail("no scene");
  if (c.scene_name.empty()) fail("no scene name");
  validate_state(c, fail);
  validate_particles(c, fail);
  validate_outputs(c, fail);
}

std::string encode_payload(const Checkpoint& c) {
  Writer w;
  visit_checkpoint(w, c);
  return std::move(w.bytes());
}

Checkpoint decode_payload(std::string_view payload, const fs::path& origin) {
  Reader r(payload, origin);
  Checkpoint c;
  visit_checkpoint(r, c);
  if (!r.done()) r.fail("bytes left over after the last field");
  validate_checkpoint(c, Refuse{origin});
  return c;
}

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T get(std::string_view bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::string encode_checkpoint(const Checkpoint& checkpoint) {
  const std::string payload = encode_payload(checkpoint);
  std::string out(kMagic, sizeof kMagic);
  put(out, kCheckpointVersion);
  put(out, kByteOrderMarker);
  put<std::uint64_t>(out, payload.size());
  put(out, fnv1a64(payload));
  out += payload;
  return out;
}

Checkpoint decode_checkpoint(std::string_view bytes, const fs::path& origin) {
  const auto refuse = [&](const std::string& what) { throw InputError(origin, what); };
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    refuse("not an sph2d checkpoint (no SPH2DCKP signature)");
  }
  if (bytes.size() < kCheckpointHeaderSize) {
    refuse("truncated checkpoint: " + std::to_string(bytes.size()) +
           " bytes, the header alone is " + std::to_string(kCheckpointHeaderSize));
  }
  const auto version = get<std::uint32_t>(bytes, 8);
  const auto marker = get<std::uint32_t>(bytes, 12);
  const auto size = get<std::uint64_t>(bytes, 16);
  const auto checksum = get<std::uint64_t>(bytes, 24);
  if (marker != kByteOrderMarker) refuse("checkpoint written on a machine of another byte order");
  if (version != kCheckpointVersion) {
    refuse("checkpoint format version " + std::to_string(version) +
           "; this sph-render reads version " + std::to_string(kCheckpointVersion) + " only");
  }
  const std::size_t have = bytes.size() - kCheckpointHeaderSize;
  if (size > have) {
    refuse("truncated checkpoint: the header announces " + std::to_string(size) +
           " payload bytes, the file holds " + std::to_string(have));
  }
  if (size < have) {
    refuse("corrupt checkpoint: " + std::to_string(have - size) +
           " bytes after the announced end of the payload");
  }
  const std::string_view payload = bytes.substr(kCheckpointHeaderSize);
  if (fnv1a64(payload) != checksum) refuse("corrupt checkpoint: checksum mismatch");
  return decode_payload(payload, origin);
}

void write_checkpoint(const fs::path& path, const Checkpoint& checkpoint) {
  write_file_atomically(path, encode_checkpoint(checkpoint), /*durable=*/true);
}

Checkpoint read_checkpoint(const fs::path& path, std::uint64_t max_bytes) {
  // A plain file only (a FIFO would block the read, a link to /dev/zero never end it), its
  // length checked before a byte is read.
  return decode_checkpoint(read_plain_file(path, max_bytes, "checkpoint"), path);
}

namespace {

/// The resolved scene's text (scene::to_toml, one key a line) without its `t_end = ` line.
std::string without_end_time(std::string_view toml) {
  std::string kept;
  kept.reserve(toml.size());
  while (!toml.empty()) {
    const std::size_t end = std::min(toml.find('\n'), toml.size());
    const std::string_view line = toml.substr(0, end);
    if (!line.starts_with("t_end = ")) {
      kept += line;
      kept += '\n';
    }
    toml.remove_prefix(std::min(end + 1, toml.size()));
  }
  return kept;
}

}  // namespace

Checkpoint read_run_checkpoint(const fs::path& dir, std::uint64_t max_bytes) {
  const fs::path path = dir / "checkpoint.bin";
  Checkpoint checkpoint = read_checkpoint(path, max_bytes);
  const fs::path summary_path = dir / "run.json";
  const auto refuse = [&](const std::string& what) {
    throw InputError(path, "not this run's checkpoint: " + what);
  };
  // run.json holds the resolved scene, as the checkpoint does: no longer than it may be.
  std::optional<std::string> text;
  try {
    text = read_plain_file(summary_path, max_bytes);
  } catch (const InputError& e) {
    refuse(std::string("cannot read ") + e.what());
  }
  const nlohmann::json summary = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!summary.is_object() || !summary.contains("scene") || !summary["scene"].is_string() ||
      !summary.contains("scene_toml") || !summary["scene_toml"].is_string()) {
    refuse(summary_path.string() + " is not a run summary with \"scene\" and \"scene_toml\"");
  }
  const auto& scene_name = summary["scene"].get_ref<const std::string&>();
  const auto& scene_toml = summary["scene_toml"].get_ref<const std::string&>();
  if (scene_name != checkpoint.scene_name) {
    refuse("it is of scene \"" + checkpoint.scene_name + "\", " + summary_path.string() +
           " of scene \"" + scene_name + "\"");
  }
  // `--resume --t-end T` extends a run: the end time is the one setting a resume may change,
  // and run.json holds the new one from the resumed run's start, its checkpoint only from
  // the next save. Every other line of the resolved scene must be the same.
  if (without_end_time(scene_toml) != without_end_time(checkpoint.scene_toml)) {
    refuse("its resolved scene differs from the one in " + summary_path.string());
  }
  return checkpoint;
}

namespace {

/// The number in NAME = prefix + digits + suffix, or -1.
std::int64_t numbered(const std::string& name, std::string_view prefix, std::string_view suffix) {
  if (name.size() <= prefix.size() + suffix.size() || !name.starts_with(prefix) ||
      !name.ends_with(suffix)) {
    return -1;
  }
  const std::string digits =
      name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.size() > 18) return -1;
  std::int64_t value = 0;
  for (const char c : digits) {
    if (c < '0' || c > '9') return -1;
    value = 10 * value + (c - '0');
  }
  return value;
}

/// Removes the entries of `folder` (if it exists) whose file name `doomed` accepts.
template <class Predicate>
void remove_where(const fs::path& folder, Predicate doomed) {
  std::error_code error;
  if (!fs::is_directory(fs::symlink_status(folder, error))) return;  // never through a link
  std::vector<fs::path> found;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (doomed(entry)) found.push_back(entry.path());
  }
  if (error) throw IoError(folder, "cannot list: " + error.message());
  for (const fs::path& path : found) {
    fs::remove(path, error);
    if (error) throw IoError(path, "cannot remove: " + error.message());
  }
}

template <class Predicate>
void remove_numbered(const fs::path& folder, std::string_view prefix, std::string_view suffix,
                     Predicate stale) {
  remove_where(folder, [&](const fs::directory_entry& entry) {
    const std::int64_t k = numbered(entry.path().filename().string(), prefix, suffix);
    return k >= 0 && stale(k);
  });
}

/// Removes the temporaries an interruption left: the run's own (run_folder.hpp), never a
/// user's notes.tmp.
void remove_temporaries(const fs::path& dir) {
  remove_where(dir, [](const fs::directory_entry& entry) {
    std::error_code error;
    return entry.is_regular_file(error) && is_run_temporary(entry.path().filename().string());
  });
  for (const RunSubfolder& folder : kRunSubfolders) {
    remove_where(dir / folder.name, [&](const fs::directory_entry& entry) {
      std::error_code error;
      const std::string name = entry.path().filename().string();
      return entry.is_regular_file(error) && !is_numbered_name(name, folder) &&
             is_run_file(name, folder);
    });
  }
}

}  // namespace

void discard_outputs_after(const fs::path& dir, std::int64_t step, const OutputProgress& outputs,
                           int dump_every) {
  remove_numbered(dir / "particles", "particles_", ".csv", [&](std::int64_t k) {
    const bool scheduled = k == 0 || (dump_every > 0 && k % dump_every == 0);
    return k > step || (k == step && !scheduled);
  });
  remove_numbered(dir / "vtk", "particles_", ".vtp", [&](std::int64_t k) {
    if (k > step) return true;
    for (const VtkStep& v : outputs.vtk) {
      if (v.step == k) return false;
    }
    return k == step;
  });
  remove_numbered(dir / "frames", "frame_", ".png",
                  [&](std::int64_t k) { return k >= outputs.frames; });
  remove_temporaries(dir);
}

}  // namespace sph::io

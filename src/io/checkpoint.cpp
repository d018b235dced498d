#include "checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include "io/io_error.hpp"

namespace sph::io {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'S', 'P', 'H', '2', 'D', 'C', 'K', 'P'};
constexpr std::uint32_t kByteOrderMarker = 0x01020304;

class Writer {
 public:
  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void text(const std::string& s) {
    value<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  template <class T>
  void array(const std::vector<T>& v) {
    value<std::uint64_t>(v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

/// Bounds-checked reads of the payload; any overrun is a malformed file.
class Reader {
 public:
  Reader(std::string_view bytes, const fs::path& origin) : bytes_(bytes), origin_(origin) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(origin_, "malformed checkpoint: " + what);
  }
  template <class T>
  T value(const char* field) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (bytes_.size() - at_ < sizeof(T)) fail(std::string("payload ends inside ") + field);
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  std::uint64_t length(const char* field, std::size_t element_size) {
    const auto n = value<std::uint64_t>(field);
    if (n > (bytes_.size() - at_) / element_size) {
      fail(std::string(field) + " claims more bytes than the payload holds");
    }
    return n;
  }
  std::string text(const char* field) {
    const std::uint64_t n = length(field, 1);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  template <class T>
  std::vector<T> array(const char* field, std::uint64_t expected) {
    const std::uint64_t n = length(field, sizeof(T));
    if (n != expected) fail(std::string(field) + " has a length other than the particle count");
    std::vector<T> v(n);
    if (n > 0) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  fs::path origin_;
  std::size_t at_ = 0;
};

// Every field of Diagnostics (a field added there belongs here, and in get_diagnostics).
void put_diagnostics(Writer& w, const Diagnostics& d) {
  w.value(d.step);
  for (const double v : {d.time, d.dt, d.kinetic_energy, d.internal_energy, d.dissipated_energy,
                         d.total_energy, d.momentum_x, d.momentum_y, d.density_min, d.density_max,
                         d.density_mean, d.max_speed, d.wall_energy, d.gravity_energy}) {
    w.value(v);
  }
  w.value(d.dt_force_violations);
}

Diagnostics get_diagnostics(Reader& r) {
  Diagnostics d;
  d.step = r.value<std::int64_t>("initial.step");
  for (double* v : {&d.time, &d.dt, &d.kinetic_energy, &d.internal_energy, &d.dissipated_energy,
                    &d.total_energy, &d.momentum_x, &d.momentum_y, &d.density_min, &d.density_max,
                    &d.density_mean, &d.max_speed, &d.wall_energy, &d.gravity_energy}) {
    *v = r.value<double>("initial diagnostics");
  }
  d.dt_force_violations = r.value<std::int64_t>("initial.dt_force_violations");
  return d;
}

std::string encode_payload(const Checkpoint& c) {
  Writer w;
  w.text(c.scene_toml);
  w.text(c.scene_name);
  w.text(c.scene_file);
  w.value(c.smoothing_length);

  const SimulationState& s = c.state;
  w.value(s.time);
  w.value(s.steps);
  w.value(s.last_dt);
  w.value(s.dissipated_energy);
  w.value(s.heating_rate);
  w.value(s.force_evaluations);
  w.value(s.last_force_violations);
  w.value(s.steps_with_violations);
  const Particles& p = s.particles;
  w.value<std::uint64_t>(p.size());
  for (const auto* field : {&p.x, &p.y, &p.vx, &p.vy, &p.ax, &p.ay, &p.mass, &p.density,
                            &p.pressure, &p.density_rate}) {
    w.array(*field);
  }
  w.array(p.id);
  w.array(p.kind);

  put_diagnostics(w, c.initial);
  w.value(c.momentum_scale);
  w.value(c.wall_seconds);

  w.value<std::uint8_t>(c.settings.render ? 1 : 0);
  w.value(c.settings.max_steps);
  w.value(c.settings.checkpoint_every);
  w.value(c.settings.vtk_every);

  const OutputProgress& o = c.outputs;
  w.value(o.csv_rows);
  w.value(o.last_csv_step);
  w.value(o.frames);
  w.value(o.frame_schedule);
  w.value(o.last_frame_time);
  w.value<std::uint8_t>(o.has_color_range ? 1 : 0);
  w.value(o.color_min);
  w.value(o.color_max);
  w.value<std::uint64_t>(o.vtk.size());
  for (const VtkStep& v : o.vtk) {
    w.value(v.step);
    w.value(v.time);
  }
  return std::move(w.bytes());
}

Checkpoint decode_payload(std::string_view payload, const fs::path& origin) {
  Reader r(payload, origin);
  Checkpoint c;
  c.scene_toml = r.text("scene_toml");
  c.scene_name = r.text("scene_name");
  c.scene_file = r.text("scene_file");
  c.smoothing_length = r.value<double>("smoothing_length");

  SimulationState& s = c.state;
  s.time = r.value<double>("time");
  s.steps = r.value<std::int64_t>("steps");
  s.last_dt = r.value<double>("last_dt");
  s.dissipated_energy = r.value<double>("dissipated_energy");
  s.heating_rate = r.value<double>("heating_rate");
  s.force_evaluations = r.value<std::int64_t>("force_evaluations");
  s.last_force_violations = r.value<std::int64_t>("last_force_violations");
  s.steps_with_violations = r.value<std::int64_t>("steps_with_violations");
  const auto n = r.value<std::uint64_t>("particle count");
  Particles& p = s.particles;
  const char* names[] = {"x",  "y",    "vx",      "vy",       "ax",
                         "ay", "mass", "density", "pressure", "density_rate"};
  std::vector<double>* fields[] = {&p.x,  &p.y,    &p.vx,      &p.vy,       &p.ax,
                                   &p.ay, &p.mass, &p.density, &p.pressure, &p.density_rate};
  for (std::size_t k = 0; k < std::size(fields); ++k)
    *fields[k] = r.array<double>(names[k], n);
  p.id = r.array<std::uint32_t>("id", n);
  p.kind = r.array<ParticleKind>("kind", n);

  c.initial = get_diagnostics(r);
  c.momentum_scale = r.value<double>("momentum_scale");
  c.wall_seconds = r.value<double>("wall_seconds");

  const auto render = r.value<std::uint8_t>("render");
  if (render > 1) r.fail("render flag is neither 0 nor 1");
  c.settings.render = render == 1;
  c.settings.max_steps = r.value<std::int64_t>("max_steps");
  c.settings.checkpoint_every = r.value<double>("checkpoint_every");
  c.settings.vtk_every = r.value<std::int64_t>("vtk_every");

  OutputProgress& o = c.outputs;
  o.csv_rows = r.value<std::int64_t>("csv_rows");
  o.last_csv_step = r.value<std::int64_t>("last_csv_step");
  o.frames = r.value<std::int64_t>("frames");
  o.frame_schedule = r.value<std::int64_t>("frame_schedule");
  o.last_frame_time = r.value<double>("last_frame_time");
  const auto has_range = r.value<std::uint8_t>("has_color_range");
  if (has_range > 1) r.fail("colour range flag is neither 0 nor 1");
  o.has_color_range = has_range == 1;
  o.color_min = r.value<double>("color_min");
  o.color_max = r.value<double>("color_max");
  const std::uint64_t vtk_count = r.length("vtk steps", 2 * sizeof(std::int64_t));
  o.vtk.resize(vtk_count);
  for (VtkStep& v : o.vtk) {
    v.step = r.value<std::int64_t>("vtk step");
    v.time = r.value<double>("vtk time");
  }
  if (!r.done()) r.fail("bytes left over after the last field");

  // The values themselves: what no run writes is refused here, the core checks the state.
  if (c.scene_toml.empty()) r.fail("no scene");
  if (!(c.smoothing_length > 0.0) || !std::isfinite(c.smoothing_length)) {
    r.fail("smoothing length is not a positive number");
  }
  if (n == 0) r.fail("no particles");
  if (s.steps < 0 || o.csv_rows < 1 || o.csv_rows > s.steps + 1 || o.last_csv_step < 0 ||
      o.last_csv_step > s.steps || o.frames < 0 || o.frame_schedule < 0 ||
      o.frames > std::numeric_limits<int>::max() ||
      o.frame_schedule > std::numeric_limits<int>::max() || c.settings.max_steps < -1 ||
      c.settings.vtk_every < 0 || !(c.settings.checkpoint_every >= 0.0) ||
      !std::isfinite(c.settings.checkpoint_every) || !std::isfinite(c.wall_seconds) ||
      !std::isfinite(c.momentum_scale) ||
      (o.has_color_range && !(o.color_min < o.color_max && std::isfinite(o.color_max)))) {
    r.fail("counters out of range");
  }
  for (const VtkStep& v : o.vtk) {
    if (v.step < 0 || v.step > s.steps || !std::isfinite(v.time)) r.fail("vtk step out of range");
  }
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

Checkpoint read_checkpoint(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw InputError(path, std::string("cannot read checkpoint: ") + std::strerror(errno));
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(path, std::string("cannot read checkpoint: ") + std::strerror(error));
    }
    if (got == 0) break;
    bytes.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return decode_checkpoint(bytes, path);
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

template <class Predicate>
void remove_numbered(const fs::path& folder, std::string_view prefix, std::string_view suffix,
                     Predicate stale) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return;
  std::vector<fs::path> doomed;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    const std::int64_t k = numbered(entry.path().filename().string(), prefix, suffix);
    if (k >= 0 && stale(k)) doomed.push_back(entry.path());
  }
  if (error) throw IoError(folder, "cannot list: " + error.message());
  for (const fs::path& path : doomed) {
    fs::remove(path, error);
    if (error) throw IoError(path, "cannot remove: " + error.message());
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
}

}  // namespace sph::io

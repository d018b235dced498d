#pragma once
/// \file checkpoint.hpp
/// DIR/checkpoint.bin: everything a run needs to continue bit for bit (sph-render --resume).
///
/// Layout (all numbers in the writing machine's byte order, which the marker records):
///
///     offset  size  field
///          0     8  magic "SPH2DCKP"
///          8     4  format version (kCheckpointVersion)
///         12     4  byte-order marker 0x01020304
///         16     8  payload size in bytes
///         24     8  FNV-1a 64 checksum of the payload
///         32     -  payload: the fields of Checkpoint in declaration order, the resolved
///                   scene followed by its FNV-1a 64 hash, the particle arrays in the
///                   order of sph::kParticleFields; strings and arrays as a u64 length
///                   followed by their bytes
///
/// A file is read only whole: a wrong magic, version or byte order, a size that is not the
/// header's, a checksum mismatch or a field that fails validation is refused with
/// InputError before anything of it is used. The checksum catches accidents only: every
/// field is validated as if the file were crafted (lengths against the bytes left before
/// anything is allocated, every number range-checked, ids a permutation).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/vtk.hpp"
#include "sph/diagnostics.hpp"
#include "sph/simulation.hpp"

namespace sph::io {

/// 2: no reorder interval; 3: the scene's hash, arrays in kParticleFields order (kind, id)
inline constexpr std::uint32_t kCheckpointVersion = 4;
inline constexpr std::size_t kCheckpointHeaderSize = 32;

/// How far the run's outputs had got when the checkpoint was taken; a resume keeps what
/// lies before this and rewrites what came after.
struct OutputProgress {
  std::int64_t csv_rows = 0;        ///< data rows in diagnostics.csv (header not counted)
  std::int64_t last_csv_step = 0;   ///< step of the last of them
  std::int64_t frames = 0;          ///< frames written: the next is frame_<frames>.png
  std::int64_t frame_schedule = 0;  ///< frame slots passed (FrameSchedule::next_index())
  double last_frame_time = -1.0;    ///< simulated time of the last frame [time]
  bool has_color_range = false;     ///< the frames' colour range is fixed (by the first frame)
  double color_min = 0.0;           ///< ... to [color_min, color_max] [quantity's unit]
  double color_max = 0.0;
  std::vector<VtkStep> vtk;  ///< the .vtp files in particles.pvd
};

/// The command-line settings of the run that a resume keeps.
struct RunSettings {
  bool render = true;             ///< frames are written
  std::int64_t max_steps = -1;    ///< --steps, or -1 for none
  double checkpoint_every = 0.0;  ///< --checkpoint-every [time], 0 for none
  std::int64_t vtk_every = 0;     ///< --vtk-every [steps], 0 for none
};

/// The longest strings a checkpoint holds [bytes] (a resolved scene, its name, its file's
/// path): encode_checkpoint refuses longer ones (std::length_error), decode_checkpoint too.
inline constexpr std::uint64_t kCheckpointMaxSceneBytes = std::uint64_t{16} << 20;
inline constexpr std::uint64_t kCheckpointMaxNameBytes = 4096;
inline constexpr std::uint64_t kCheckpointMaxPathBytes = 4096;

struct Checkpoint {
  std::string scene_toml;  ///< the resolved scene (scene::to_toml), every --set applied
  std::string scene_name;
  std::string scene_file;         ///< the scene file the run started from (for run.json)
  double smoothing_length = 0.0;  ///< h the run used [length]
  SimulationState state;          ///< the core's whole state
  Diagnostics initial;            ///< the step-0 row (drifts in run.json are relative to it)
  double momentum_scale = 0.0;    ///< sum m |v| at t = 0 (the momentum drift's scale)
  double wall_seconds = 0.0;      ///< wall time spent stepping so far [s]
  RunSettings settings;
  OutputProgress outputs;
};

/// The file's bytes (header and payload).
std::string encode_checkpoint(const Checkpoint& checkpoint);
/// Decodes and validates; `origin` names the file in messages. Throws InputError.
Checkpoint decode_checkpoint(std::string_view bytes, const std::filesystem::path& origin);

/// Writes atomically and durably (temporary name, fsync, rename, fsync of the folder).
/// Throws IoError.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
/// The largest checkpoint file read_checkpoint reads unless told a smaller bound [bytes].
inline constexpr std::uint64_t kMaxCheckpointBytes = std::uint64_t{1} << 40;

/// Reads and decodes. Throws InputError (missing, truncated, corrupt, other version; not a
/// plain file: a link, FIFO, device or hard link; longer than `max_bytes`, refused before
/// it is read).
Checkpoint read_checkpoint(const std::filesystem::path& path,
                           std::uint64_t max_bytes = kMaxCheckpointBytes);

/// The checkpoint of the run in `dir`: reads DIR/checkpoint.bin (read_checkpoint) and refuses
/// it with InputError unless DIR/run.json names the same scene (key "scene") and the same
/// resolved scene (key "scene_toml", compared exactly, and its hash with the checkpoint's):
/// a checkpoint copied in from another run is not resumed. Both must be plain files (see
/// run_folder.hpp), the checkpoint at most `max_bytes` long. Changes nothing.
Checkpoint read_run_checkpoint(const std::filesystem::path& dir,
                               std::uint64_t max_bytes = kMaxCheckpointBytes);

/// FNV-1a, 64 bits.
std::uint64_t fnv1a64(std::string_view bytes);

/// Removes the outputs of `dir` that come after a checkpoint at `step`, which a resumed run writes
/// anew: particle dumps and .vtp files of later steps (and of the checkpoint's step when no
/// schedule asked for them, i.e. those an interruption added), frames from number
/// outputs.frames on; and the temporaries of atomic writes an interruption left (hidden
/// `.NAME.tmp-*` and `NAME.tmp`, `NAME.tmp-*` files of frames, dumps, .vtp files, run.json
/// and the checkpoint, in `dir` and its frames/, particles/ and vtk/ folders only).
/// particles.pvd is rewritten. Call it only after the checkpoint and the
/// CSV were accepted. Throws IoError.
void discard_outputs_after(const std::filesystem::path& dir, std::int64_t step,
                           const OutputProgress& outputs, int dump_every);

}  // namespace sph::io

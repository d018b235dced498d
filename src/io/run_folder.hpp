#pragma once
/// \file run_folder.hpp
/// The run folder as untrusted input. A run folder may be a colleague's, unpacked from an
/// archive or left in a shared scratch space, so whatever already lies in it under a name
/// the program writes or reads is checked before it is used: only a plain file with a
/// single link, or a real folder where a folder is expected, is ever opened, written,
/// truncated or removed. A symbolic link, FIFO, socket, device, or a hard link to a file
/// elsewhere (more than one link) is refused with InputError (exit 2) naming it.
///
/// The checks are made twice: once over the whole folder before anything is written
/// (check_run_folder), and again where each file is opened (O_NOFOLLOW, O_NONBLOCK, then
/// fstat(2) of the open descriptor), so a link planted while the run goes on is refused
/// too. Temporaries are created with O_EXCL | O_NOFOLLOW under names with the process's id,
/// and moved into place with rename(2), which replaces a directory entry and never follows
/// a link at the final name.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace sph::io {

/// The plain files a run writes directly in its folder (besides the video, whose name is
/// the scene's, and the temporaries of each).
inline constexpr const char* kRunFiles[] = {"diagnostics.csv", "run.json", "diagnostics.png",
                                            "checkpoint.bin", "particles.pvd"};
/// The folders a run writes in its folder, each with the pattern of its numbered files.
struct RunSubfolder {
  const char* name;    ///< "frames", "particles", "vtk"
  const char* prefix;  ///< of the numbered file names, e.g. "frame_"
  const char* suffix;  ///< e.g. ".png"
};
inline constexpr RunSubfolder kRunSubfolders[] = {
    {"frames", "frame_", ".png"},
    {"particles", "particles_", ".csv"},
    {"vtk", "particles_", ".vtp"},
};

/// The name `name` is a temporary of, or "" if it is none: NAME for NAME.tmp (an older
/// writer's), NAME.tmp-SUFFIX (AtomicFile's, temporary_path) and .NAME.tmp-SUFFIX (the PNG
/// writer's).
std::string_view temporary_of(std::string_view name);

/// Whether `name`, directly in a run folder, is a temporary of the run's: of one of
/// kRunFiles or `extra_files`, of the writability probe (.write-test*), or a helper
/// script's (.partial-*: make-video.sh's video, plot-diagnostics's chart). A user's
/// notes.tmp is not.
bool is_run_temporary(std::string_view name, const std::vector<std::string>& extra_files = {});

/// Whether `name` is PREFIX + digits + SUFFIX of `folder`'s numbered files.
bool is_numbered_name(std::string_view name, const RunSubfolder& folder);

/// Whether `name`, in `folder`, is a numbered file of the run's or a temporary of one.
bool is_run_file(std::string_view name, const RunSubfolder& folder);

/// Why `path` (not followed if a link) cannot be a plain file this program opens, or "" if
/// it can: missing (`missing_ok`) or a regular file with one link.
std::string plain_file_problem(const std::filesystem::path& path, bool missing_ok = true);

/// Throws InputError unless `path` is missing or a plain file (plain_file_problem).
void check_plain_file(const std::filesystem::path& path);

/// Throws InputError unless `path` is missing or a real folder (not a link to one).
void check_plain_folder(const std::filesystem::path& path);

/// Checks, before anything is written, every entry of `dir` under a name the run writes
/// or reads (kRunFiles, the lock file, `extra_files` such as the video's name, the
/// temporaries, the subfolders of kRunSubfolders and their numbered files and
/// temporaries): each must be a plain file (one link) or, for a subfolder, a real folder.
/// Throws InputError naming the first that is not. A missing `dir` passes.
void check_run_folder(const std::filesystem::path& dir,
                      const std::vector<std::string>& extra_files = {});

/// `folder` (one of a run folder's subfolders) as a folder: created if missing (its parent
/// must exist), accepted if a real folder, else InputError (a link, even to a folder, is
/// refused).
void make_run_subfolder(const std::filesystem::path& folder);

/// Opens `path` with `flags` | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC (O_NONBLOCK so that a
/// FIFO cannot block the open; cleared again on the descriptor) and checks the descriptor
/// is a regular file with one link; returns it. Throws InputError (naming what it is)
/// otherwise, or when it cannot be opened ("cannot read WHAT: ..." with `what`). `flags`
/// must not hold O_CREAT.
int open_plain_file(const std::filesystem::path& path, int flags, const std::string& what = "file");

/// The whole of the plain file `path` (open_plain_file), refused with InputError if it is
/// longer than `max_bytes`, before any of it is read. `what` names the file in the message
/// when it cannot be opened or read ("cannot read checkpoint: No such file or directory").
std::string read_plain_file(const std::filesystem::path& path, std::uint64_t max_bytes,
                            const std::string& what = "file");

/// Creates `path` exclusively (O_CREAT | O_EXCL | O_NOFOLLOW: never an existing file, never
/// through a link) for writing, mode 0644; returns the descriptor or throws IoError.
int create_new_file(const std::filesystem::path& path);

/// A name for a temporary of `path` in the same folder, unique in this process:
/// NAME.tmp-PID-N.
std::filesystem::path temporary_path(const std::filesystem::path& path);

}  // namespace sph::io

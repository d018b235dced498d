#pragma once
/// \file helpers.hpp
/// The helper programs a run starts (scripts/plot-diagnostics, scripts/make-video.sh):
/// with an argument vector, never through a shell, so that no folder or scene name is ever
/// read as a command.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sph::app {

/// How a helper ended.
struct HelperResult {
  int status = 0;  ///< its exit status; 127 when it could not be started
  int signal = 0;  ///< the SIGINT or SIGTERM this process got while waiting, or 0
};

/// Starts `program` with `args` (posix_spawn, same process group, so a terminal's Ctrl-C
/// reaches it too) and waits for it. With `quiet`, its stdout goes to /dev/null (through
/// the spawn's file actions). A SIGINT or SIGTERM this process gets meanwhile (see
/// interrupt.hpp) is passed on to the child, which is still waited for.
HelperResult run_helper(const std::filesystem::path& program, const std::vector<std::string>& args,
                        bool quiet);

/// The first executable `name` in the folders of $PATH, or nullopt.
std::optional<std::filesystem::path> find_on_path(const std::string& name);

}  // namespace sph::app

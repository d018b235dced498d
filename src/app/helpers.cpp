#include "app/helpers.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "app/interrupt.hpp"

extern char** environ;

namespace sph::app {

namespace fs = std::filesystem;

namespace {

/// posix_spawn's file actions for a quiet helper: stdout to /dev/null.
class FileActions {
 public:
  explicit FileActions(bool quiet) {
    posix_spawn_file_actions_init(&actions_);
    if (quiet) {
      posix_spawn_file_actions_addopen(&actions_, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    }
  }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  const posix_spawn_file_actions_t* get() const { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

}  // namespace

HelperResult run_helper(const fs::path& program, const std::vector<std::string>& args, bool quiet) {
  std::vector<std::string> all{program.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all)
    argv.push_back(a.data());
  argv.push_back(nullptr);

  HelperResult result;
  const FileActions actions(quiet);
  pid_t child = -1;
  std::fflush(nullptr);  // what sph-render printed comes before what the helper prints
  if (posix_spawn(&child, program.c_str(), actions.get(), nullptr, argv.data(), environ) != 0) {
    result.status = 127;
    return result;
  }
  // A signal taken after the start (before or while waiting: waitpid returns EINTR) is
  // passed on, and the child still waited for. One noted before the start is not: an
  // interrupted run still gets its chart, and a second Ctrl-C ends everything at once.
  const int before = interrupt_signal();
  int status = 0;
  bool forwarded = false;
  for (;;) {
    const int signal_number = interrupt_signal();
    if (before == 0 && signal_number != 0 && !forwarded) {
      kill(child, signal_number);
      forwarded = true;
    }
    if (waitpid(child, &status, 0) >= 0) break;
    if (errno != EINTR) {
      result.status = 127;
      return result;
    }
  }
  result.signal = before == 0 ? interrupt_signal() : 0;
  if (WIFEXITED(status)) {
    result.status = WEXITSTATUS(status);
  } else {
    result.status = 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  }
  return result;
}

std::optional<fs::path> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  const std::string folders = path;
  std::size_t start = 0;
  while (start <= folders.size()) {
    const std::size_t end = std::min(folders.find(':', start), folders.size());
    const fs::path dir = end > start ? fs::path(folders.substr(start, end - start)) : fs::path(".");
    const fs::path candidate = dir / name;
    std::error_code error;
    if (fs::is_regular_file(candidate, error) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
    start = end + 1;
  }
  return std::nullopt;
}

}  // namespace sph::app

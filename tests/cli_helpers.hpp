#pragma once
// Running sph-render from the resilience tests: to completion (popen), or as a child whose
// pid the test holds (fork/exec), with an optional file-size limit, so that signals can be
// sent to it and a full disk can be imitated.

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace sph::testing {

namespace fs = std::filesystem;

struct CliResult {
  int exit_code = -1;  ///< the exit status, or -1 if it did not exit normally
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command to completion, capturing stdout and stderr together.
inline CliResult run_shell(const std::string& shell_command) {
  const std::string command = shell_command + " 2>&1";
  CliResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr)
    r.output += buffer;
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

#ifdef SPH_RENDER_EXE
/// Runs `sph-render ARGS` through the shell to completion.
inline CliResult run_cli(const std::string& args) {
  return run_shell(std::string(SPH_RENDER_EXE) + " " + args);
}

/// sph-render started as a child process, its output going to `log`.
class CliProcess {
 public:
  /// `file_size_limit`: RLIMIT_FSIZE in bytes for the child, with SIGXFSZ ignored so that a
  /// write past it fails with EFBIG as on a full disk.
  CliProcess(const std::vector<std::string>& args, const fs::path& log,
             std::optional<rlim_t> file_size_limit = std::nullopt) {
    pid_ = fork();
    if (pid_ == 0) {
      std::FILE* out = std::fopen(log.c_str(), "w");
      if (out != nullptr) {
        dup2(fileno(out), STDOUT_FILENO);
        dup2(fileno(out), STDERR_FILENO);
      }
      if (file_size_limit) {
        signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{*file_size_limit, *file_size_limit};
        setrlimit(RLIMIT_FSIZE, &limit);
      }
      std::vector<std::string> all{SPH_RENDER_EXE};
      all.insert(all.end(), args.begin(), args.end());
      std::vector<char*> argv;
      for (std::string& a : all)
        argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(SPH_RENDER_EXE, argv.data());
      _exit(127);
    }
  }
  ~CliProcess() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      wait();
    }
  }
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal_it(int signal_number) const { kill(pid_, signal_number); }
  /// Without waiting: -2 while it runs, else its exit status (-1 if killed by a signal).
  int poll() {
    if (waited_) return status_;
    int status = 0;
    const pid_t got = waitpid(pid_, &status, WNOHANG);
    if (got == 0 || got < 0) return -2;
    waited_ = true;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return status_;
  }
  /// Waits for the exit; returns the exit status (-1 if killed by a signal).
  int wait() {
    if (waited_) return status_;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0) {
    }
    waited_ = true;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return status_;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool waited_ = false;
};

#endif  // SPH_RENDER_EXE

inline std::string scene_path(const std::string& name) {
  return std::string(SPH_SOURCE_DIR) + "/assets/scenes/" + name + ".toml";
}

/// An empty place for a test's output folder (the folder itself does not exist).
inline fs::path fresh_dir(const std::string& suite, const std::string& name) {
  const fs::path dir = fs::path(SPH_BINARY_DIR) / (suite + "_out") / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

inline std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int count_lines(const std::string& text) {
  int n = 0;
  for (const char c : text)
    n += c == '\n';
  return n;
}

/// Polls until `done` holds or `seconds` pass; returns whether it held.
template <class F>
bool wait_for(F done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return done();
}

}  // namespace sph::testing

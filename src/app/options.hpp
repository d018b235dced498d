#pragma once
/// \file options.hpp
/// sph-render's command line (CLI11): what to run, where, and which options a resumed run
/// refuses. Parsing reads no file and writes nothing.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph::app {

/// Bad arguments or input found before the run starts: exit 2, nothing written.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The most OpenMP threads --threads accepts.
inline constexpr long long kMaxThreads = 1024;

struct Options {
  enum class Action { run, help, version };
  Action action = Action::run;
  std::filesystem::path scene_file;
  std::filesystem::path out;
  bool force = false;
  std::vector<std::string> overrides;  ///< KEY=VALUE, in command-line order
  std::optional<long long> steps;
  std::optional<int> threads;  ///< as given, 1 .. kMaxThreads (capped to the cores later)
  bool fixed_threads = false;  ///< --fixed-threads: every step on all the threads
  bool render = true;
  bool plot = true;
  bool quiet = false;
  bool resume = false;                     ///< --resume: continue the run in `out`
  std::optional<double> checkpoint_every;  ///< simulated time between checkpoints
  std::optional<long long> vtk_every;      ///< steps between .vtp files
};

/// Parses `args` (without the program name). Throws UsageError with a one-line message:
/// an unknown option names the nearest known one ("did you mean --threads?").
Options parse_options(const std::vector<std::string>& args);

/// The --help text: usage lines, every option with its help, the output files, exit codes.
std::string help_text();

/// Levenshtein distance between `a` and `b` (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The long option nearest to `unknown` by edit distance ("--treads" -> "--threads"), or ""
/// when none is within a third of its length (at least 2 edits).
std::string nearest_option(const std::string& unknown);

}  // namespace sph::app

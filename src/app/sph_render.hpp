#pragma once
/// \file sph_render.hpp
/// The whole sph-render command, callable in-process: parse, run, map errors to exit codes.
/// No std::exit and no state kept between calls, so a test may call it many times.

#include <string>
#include <vector>

namespace sph::app {

/// Runs `sph-render ARGS` (`args` without the program name); returns the exit code:
/// 0 completed, 2 bad input, 3 diverged, 4 output not writable, 130 / 143 interrupted.
/// Messages go to stderr, the summary and --help to stdout.
int sph_render(const std::vector<std::string>& args);

/// The same with main's arguments (argv[0] is the program name).
int sph_render(int argc, char** argv);

}  // namespace sph::app

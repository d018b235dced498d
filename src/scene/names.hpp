#pragma once
/// \file names.hpp
/// What a scene may put in a file name or an expression: the rules of `name`,
/// `output.video_name` and the muParser keys. Private to src/scene.

#include <optional>
#include <string>
#include <string_view>

namespace sph::scene::detail {

/// The longest `name` or `output.video_name` [bytes].
inline constexpr std::size_t max_name_bytes = 100;

/// What a video name ends in (the encoder writes H.264 in MP4).
inline constexpr std::string_view video_suffix = ".mp4";

/// The rule of a name, in words, for the key reference.
std::string name_rule();

/// Why `name` cannot name a run (it becomes a file name inside the output folder and an
/// argument to helper programs), or nullopt: empty, longer than max_name_bytes, a path
/// separator, "..", a quote, a control character, or a leading '-' or '.'.
std::optional<std::string> name_problem(std::string_view name);

/// The name must end in video_suffix, and its stem pass name_problem.
std::optional<std::string> video_name_problem(std::string_view name);

/// Why `expression` is not a pure expression (it holds a muParser assignment `=`, `+=`,
/// ...), or nullopt. Comparisons (==, <=, >=, !=) are expressions.
std::optional<std::string> assignment_in(std::string_view expression);

}  // namespace sph::scene::detail

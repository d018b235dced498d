#pragma once
/// \file structure.hpp
/// What a scene's text may be before the TOML parser sees it: toml++ recurses once per level
/// of nesting (a table header 50,000 levels deep, `[[[[...]]]]` or `{a={a=...}}` crashed it on
/// its stack), so sizes and depths are bounded by a small lexer of TOML's strings and comments
/// first. Private to src/scene.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace sph::scene::detail {

/// The most bytes of a scene's text (a file, a checkpoint's resolved scene): 1 MiB, some 170
/// times the largest shipped scene (taylor_green.toml, 6 KB, mostly comments); the resolved
/// scene of any scene the reader accepts stays under it (every string at most max_text_bytes,
/// at most max_segments wall segments; tests/scene_hostile_test.cpp, WrittenReadsBack).
inline constexpr std::size_t max_scene_bytes = std::size_t{1} << 20;

/// The deepest nesting: dotted parts of a table header or a key, and `[` / `{` in a value.
/// A scene needs 3 ([fluid.viscosity], walls.segments' [[...]]).
inline constexpr int max_nesting = 64;

/// Where the text breaks a bound, and which.
struct StructureProblem {
  int line = 1;
  int column = 1;
  std::string key;  ///< the key whose value nests too deep ("initial.u"); "" for a header or key
  std::string message;
};

/// The first place `text` nests deeper than max_nesting, or nullopt. Brackets, braces and
/// dots in strings and comments do not count; where the lexer cannot tell, it counts.
std::optional<StructureProblem> structure_problem(std::string_view text);

}  // namespace sph::scene::detail

#pragma once
/// \file key_table.hpp
/// The one declaration of every scene key: its path, type, unit, default, rule, one-line
/// doc and the member it fills. The reader (read_keys), the resolved scene (to_toml), the
/// unknown-key check, the error messages and the key reference of docs/SCENES.md
/// (key_reference_markdown) all walk this table. Private to src/scene.

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "reader.hpp"
#include "scene.hpp"

namespace sph::scene::detail {

/// How a key's value is written in TOML.
enum class KeyKind { number, integer, boolean, text, expression, pair, words, segments };

/// What the keys read after the lattice is laid out need: its fitted spacing and h.
struct Layout {
  double dx = 0.0;  ///< fitted lattice spacing [length]
  double h = 0.0;   ///< smoothing length h_over_dx * dx [length]
};

/// One scene key.
struct Key {
  std::string_view path;            ///< dotted path, "fluid.sound_speed"
  KeyKind kind;                     ///< its TOML type
  std::string_view unit;            ///< "-" for none
  std::string_view doc;             ///< one line for the reference
  std::string default_text;         ///< the default, as TOML or in words (default_in_words)
  bool default_in_words = false;    ///< the default follows from other keys, described in words
  std::string rule;                 ///< the valid values, in words
  std::vector<std::string> fields;  ///< SimulationParams members it fills (for core errors)
  bool after_layout = false;        ///< read once the lattice layout is known ([walls], [shifting])
  /// Reads the key (or its default) into the scene, checking its own rule.
  std::function<void(const SceneReader&, Scene&, const Layout&)> read;
  /// The value as TOML text for to_toml; nullopt leaves the key out.
  std::function<std::optional<std::string>(const Scene&)> write;
};

/// Every key, in the order of to_toml and of the reference.
const std::vector<Key>& keys();

/// The key of `path`, or nullptr.
const Key* find_key(std::string_view path);

/// True for "fluid", "fluid.viscosity", ...: a strict prefix of a known key.
bool is_group(std::string_view path);

/// "[time] holds: integrator, cfl, ..." (groups shown as [group]), for unknown-key messages.
std::string children_text(std::string_view group);

/// The key that fills the SimulationParams member `field`, or "" when none does.
std::string_view key_of_field(std::string_view field);

/// The keys read before (false) or after (true) the lattice layout, in table order.
void read_keys(const SceneReader& reader, Scene& scene, const Layout& layout, bool after_layout);

/// The keys of each wall model (walls.model): a scene of one model refuses the other's and
/// writes only its own.
inline constexpr std::array<std::string_view, 6> repulsive_wall_keys{
    "walls.spacing", "walls.strength", "walls.cutoff", "walls.p1", "walls.p2", "walls.in_density"};
inline constexpr std::array<std::string_view, 6> generalised_wall_keys{
    "walls.layers",      "walls.free_slip",    "walls.left_speed",
    "walls.right_speed", "walls.bottom_speed", "walls.top_speed"};

}  // namespace sph::scene::detail

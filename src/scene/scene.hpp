#pragma once
/// \file scene.hpp
/// Scene files: a TOML description of one run (box, fluid, lattice, initial velocity field,
/// time stepping and output), parsed and validated into the core's plain configuration
/// structs. Every key is declared once (key_table.cpp): its type, unit, default, range and
/// doc; key_reference_markdown() writes the reference table of docs/SCENES.md from it.
///
/// The core (src/sph) knows nothing of this library; this library only fills its structs.

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sph/config.hpp"
#include "sph/lattice.hpp"
#include "sph/particles.hpp"

namespace sph::scene {

/// What a run writes, and how its frames look. The `[output]` group of a scene file.
struct OutputParams {
  int csv_every = 1;   ///< steps between rows of diagnostics.csv (>= 1) [steps]
  int dump_every = 0;  ///< steps between particle CSV dumps; 0 = first and final state only
  double fps = 30.0;   ///< frames per unit of simulated time, (0, 1e4] [1/time]
  /// Seconds of video per unit of simulated time (> 0) [s/time]: the video plays at
  /// fps / playback frames a second. The loader's default, max(1, 3 / t_end), makes every
  /// video last max(t_end, 3) s.
  double playback = 1.0;
  std::string color = "density";  ///< coloured quantity: density | speed | pressure |
                                  ///< vorticity | dye | id
  std::string mode = "field";     ///< field (kernel-interpolated image) | particles (splats)
  int width = 512;                ///< frame width, even, 64 .. 8192 [pixels]
  int height = 512;               ///< frame height, even, 64 .. 8192 [pixels]
  bool has_color_range = false;   ///< true: the range below; false: auto (render::auto_color_range)
  double color_min = 0.0;         ///< value mapped to the low end of the colormap [unit of color]
  double color_max = 1.0;         ///< value mapped to the high end (> color_min)
  bool color_range_symmetric = false;  ///< auto, symmetric about color_centre
  double color_centre = 0.0;           ///< centre of a symmetric range [unit of color]
  std::string units = "none";          ///< none | SI: units on the time label and colour bar
  bool arrows = false;                 ///< velocity arrows over the frames
  std::string dye;  ///< muParser expression in x, y: each particle's dye at t = 0; "" = none
  std::string colormap = "auto";  ///< colormap name for the renderer; auto: diverging about rho0
                                  ///< for density, viridis otherwise
  bool video = false;             ///< also encode the frames as a video
  std::string video_name;         ///< video file name; the loader sets name + ".mp4"
};

/// One resolved scene: every setting of a run, defaults filled in and overrides applied.
struct Scene {
  std::string name;              ///< run name; defaults to the file's stem
  std::filesystem::path source;  ///< the file it was loaded from
  std::string description;       ///< free text, for run.json and the README of a run
  sph::SimulationParams sim;     ///< domain, fluid, time stepping, divergence limit
  sph::LatticeParams lattice;    ///< initial lattice
  std::string fill = "1";        ///< muParser expression in x, y; fluid where it is != 0
  std::string velocity_u = "0";  ///< muParser expression for the initial u(x, y) [length/time]
  std::string velocity_v = "0";  ///< muParser expression for the initial v(x, y) [length/time]
  std::string density;           ///< muParser expression for the initial rho(x, y) with
                                 ///< fluid.initial_density = "expression"; "" = none
  sph::WallLayout walls;         ///< where wall particles go; their force is sim.walls
  int wall_layers = 0;           ///< generalised walls: layers beyond each walled edge
  std::string wall_region;       ///< muParser expression; walls on the outline of where it is
                                 ///< != 0 (a solid the fluid does not fill); "" = none
  OutputParams output;           ///< output settings
};

/// A scene that cannot be read or is invalid. what() is one line:
/// `FILE:LINE:COL: key 'group.key': message`, or `FILE: message` where no position applies
/// (a missing file), or `--set group.key=value: message` for a bad override.
class SceneError : public std::runtime_error {
 public:
  /// \param where  "FILE:LINE:COL", "FILE" or "--set group.key=value"
  /// \param key    dotted key path the error is about; empty when it concerns no key
  SceneError(std::string where, std::string key, std::string_view message);
  /// The location part of what(): "FILE:LINE:COL", "FILE" or "--set group.key=value".
  const std::string& where() const { return where_; }
  /// The dotted key path ("fluid.viscosity.alpha"), or empty.
  const std::string& key() const { return key_; }

 private:
  std::string where_;
  std::string key_;
};

/// The one-line message of a SceneError (newlines in `message` become spaces).
/// The key part is left out when `key` is empty or `where` is an override ("--set ...").
std::string format_scene_error(std::string_view where, std::string_view key,
                               std::string_view message);

/// Called by load_scene once the scene is valid and its lattice laid out, before the lattice
/// is walked (which takes time in proportion to its sites): the place to refuse a scene too
/// large for the machine. It may throw; load_scene lets the exception through.
using LayoutCheck = std::function<void(const Scene& scene, const sph::LatticeLayout& layout)>;

/// Reads, overrides and validates a scene file.
/// \param overrides  "group.key=value" or "group.sub.key=value" (as given to --set); the value
///                   is read as a TOML value (`0.5`, `true`, `"x"`, `[0.9, 1.1]`), and text that
///                   is not one (`euler`, `sin(x)`) as a string; it replaces the file's value
///                   before validation, so the same checks apply.
/// Compiles the expressions and walks the lattice once (the fill must select a site and the
/// velocity be finite there); sets `sim.smoothing_length` from the adjusted spacing.
/// A lattice of more sites than the core can number (2^32 - 1) is refused before it is laid.
/// \throws SceneError on any problem, naming the file, line, column and key.
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
                 const LayoutCheck& check_layout = {});

/// load_scene on text in memory (a checkpoint's resolved scene, a fuzzer's input); `file`
/// names it in messages and gives the default run name.
Scene parse_scene(const std::string& content, const std::filesystem::path& file,
                  const std::vector<std::string>& overrides = {},
                  const LayoutCheck& check_layout = {});

/// The initial particles of `scene`: sph::build_lattice with the fill region
/// `fill(x, y) != 0` and the velocity (u(x, y), v(x, y)). Sets `scene.sim.smoothing_length`.
/// \throws SceneError if an expression does not compile or a velocity is not finite.
sph::Particles make_particles(Scene& scene);

/// The key reference: a Markdown table of every key (type, unit, default, valid values,
/// meaning) in the order of to_toml, as docs/SCENES.md holds it (tests/scene_keys_main.cpp
/// prints it; a test checks the document is current).
std::string key_reference_markdown();

/// A libFuzzer dictionary (one "entry" a line) of the key table's words: every key's name and
/// dotted path, its group's table headers ([g], [[g]]), its quoted spellings ("leaf", "g.leaf",
/// "g".leaf), a "#set path=" override line of scene_fuzz, and the words of each choice key;
/// tests/fuzz/scene.dict holds it (sph-scene-keys --update-dict, checked by a test).
std::string fuzz_dictionary();

/// The scene key that fills the SimulationParams member `field` (a sph::ParamError's field,
/// "fluid.sound_speed"), or "" when no key does ("threads").
std::string scene_key_of_field(std::string_view field);

/// The resolved scene as TOML text with every key written out; load_scene reads it back to
/// an equal Scene (except `source`). run.json and checkpoints embed it.
std::string to_toml(const Scene& scene);

}  // namespace sph::scene

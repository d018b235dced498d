#pragma once
// The shipped scenes, read from assets/scenes: every test that visits "each shipped scene"
// takes its list here, so a new scene is tested without editing a list, and an empty or
// missing folder fails (ShippedScenes.FolderIsNotEmpty, in scene_test).

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace sph_test {

inline std::filesystem::path scenes_folder() {
  return std::filesystem::path(SPH_SOURCE_DIR) / "assets" / "scenes";
}

/// The stems of assets/scenes/*.toml, sorted; empty when there are none (or no folder).
inline std::vector<std::string> shipped_scene_names() {
  std::vector<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(scenes_folder(), error)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace sph_test

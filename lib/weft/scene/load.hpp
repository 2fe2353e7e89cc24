#pragma once
// Scene loading: a JSON scene file (format v1, scenes/README.md) to resolved, world-space `Scene` data.
#include <string>

#include "weft/scene/scene.hpp"

namespace weft::scene {

/// Loads and resolves a scene file. Throws InputError (bad content: exit 2) or IoError (unreadable scene or
/// asset: exit 3).
Scene load_scene(const std::string& path);
/// Same, from text; `path` is used in messages and asset paths resolve against `base_dir`.
Scene load_scene_text(const std::string& text, const std::string& path, const std::string& base_dir);

}  // namespace weft::scene

#pragma once
// Scene texts written elsewhere than their source (study rungs, wedge variants) keep working: their asset paths
// are made absolute.
#include <nlohmann/json.hpp>
#include <string>

namespace weft::scene {

/// Rewrites every relative mesh `file` and `pattern` of the cloths and obstacles of `scene` (a scene's JSON) as an
/// absolute path, resolved against `base_dir` as the loader resolves it.
void make_asset_paths_absolute(nlohmann::ordered_json& scene, const std::string& base_dir);

}  // namespace weft::scene

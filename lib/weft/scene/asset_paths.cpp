#include "weft/scene/asset_paths.hpp"

#include <filesystem>

namespace weft::scene {

void make_asset_paths_absolute(nlohmann::ordered_json& scene, const std::string& base_dir) {
  namespace fs = std::filesystem;
  const fs::path base = fs::absolute(base_dir.empty() ? fs::path(".") : fs::path(base_dir));
  const auto absolute = [&](nlohmann::ordered_json& mesh) {
    for (const char* key : {"file", "pattern"})
      if (mesh.is_object() && mesh.contains(key) && mesh[key].is_string() &&
          fs::path(mesh[key].get<std::string>()).is_relative())
        mesh[key] = (base / mesh[key].get<std::string>()).lexically_normal().string();
  };
  if (scene.contains("cloths") && scene["cloths"].is_array())
    for (auto& c : scene["cloths"])
      if (c.is_object() && c.contains("mesh")) absolute(c["mesh"]);
  if (scene.contains("obstacles") && scene["obstacles"].is_array())
    for (auto& o : scene["obstacles"])
      if (o.is_object() && o.contains("shape") && o["shape"].is_object() && o["shape"].contains("mesh"))
        absolute(o["shape"]["mesh"]);
}

}  // namespace weft::scene

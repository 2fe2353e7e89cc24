#pragma once
// Readers shared by pins and sticky zones: which cloth vertices they hold, and what they hold them to.
#include <string>
#include <utility>
#include <vector>

#include "weft/core/json_reader.hpp"
#include "weft/scene/scene.hpp"

namespace weft::scene::detail {

/// The vertices whose positions (m, world) lie in the object at `key` of `parent`, {"min": [..], "max": [..]},
/// boundaries included; sorted.
std::vector<int> read_box_selection(ObjectReader& parent, const std::string& key, const Vec3s& positions);
/// The vertices with a texture coordinate in the object at `key`, {"min": [u, v], "max": [u, v]}; an error when
/// the mesh has no UVs.
std::vector<int> read_uv_selection(ObjectReader& parent, const std::string& key,
                                   const std::vector<std::pair<int, Vec2>>& uvs);
/// An array of vertex indices in [0, vertex_count).
std::vector<int> read_index_selection(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                                      int vertex_count);
/// {"obstacle": "name"} or {"world": true}; the obstacle's index is resolved later (resolve_target).
Target read_target(const Document& doc, const nlohmann::json& value, const std::string& pointer);
/// Sets target.obstacle_index from the names of `obstacles`; a name that is not there is an error at the target.
void resolve_target(const Document& doc, const std::vector<Obstacle>& obstacles, Target& target);

}  // namespace weft::scene::detail

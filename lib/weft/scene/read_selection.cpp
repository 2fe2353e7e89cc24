#include "weft/scene/read_selection.hpp"

#include <algorithm>

namespace weft::scene::detail {

std::vector<int> read_box_selection(ObjectReader& parent, const std::string& key, const Vec3s& positions) {
  const Document& doc = parent.document();
  ObjectReader box = parent.object(key, {"min", "max"});
  const Vec3 lo = read_vec3(doc, box.require("min"), box.pointer_of("min"));
  const Vec3 hi = read_vec3(doc, box.require("max"), box.pointer_of("max"));
  box.finish();
  if ((lo.array() > hi.array()).any()) {
    doc.fail_expected(box.pointer_of("max"), box.require("max"),
                      "a corner >= min " + format_vec3(lo) + " in every coordinate");
  }
  std::vector<int> vertices;
  for (std::size_t v = 0; v < positions.size(); ++v)
    if ((positions[v].array() >= lo.array()).all() && (positions[v].array() <= hi.array()).all())
      vertices.push_back(static_cast<int>(v));
  return vertices;
}

std::vector<int> read_uv_selection(ObjectReader& parent, const std::string& key,
                                   const std::vector<std::pair<int, Vec2>>& uvs) {
  const Document& doc = parent.document();
  if (uvs.empty()) doc.fail(parent.pointer_of(key), "the cloth's mesh has no texture coordinates to select by");
  ObjectReader box = parent.object(key, {"min", "max"});
  const std::vector<double> lo = read_numbers(doc, box.require("min"), box.pointer_of("min"), 2);
  const std::vector<double> hi = read_numbers(doc, box.require("max"), box.pointer_of("max"), 2);
  box.finish();
  if (lo[0] > hi[0] || lo[1] > hi[1])
    doc.fail_expected(box.pointer_of("max"), box.require("max"), "a corner >= min in both coordinates");
  std::vector<int> vertices;
  for (const auto& [v, uv] : uvs)
    if (uv[0] >= lo[0] && uv[0] <= hi[0] && uv[1] >= lo[1] && uv[1] <= hi[1]) vertices.push_back(v);
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

std::vector<int> read_index_selection(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                                      int vertex_count) {
  const nlohmann::json& list = read_array(doc, value, pointer, "vertex indices");
  std::vector<int> vertices;
  for (std::size_t k = 0; k < list.size(); ++k)
    vertices.push_back(
        read_integer(doc, list[k], append_pointer(pointer, std::to_string(k)), Range::closed(0, vertex_count - 1)));
  return vertices;
}

Target read_target(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  ObjectReader r(doc, value, pointer, {"obstacle", "world"});
  Target target;
  target.pointer = pointer;
  if (r.exactly_one_of({"obstacle", "world"}) == "obstacle") {
    target.obstacle = r.string("obstacle");
  } else if (!read_boolean(doc, r.require("world"), r.pointer_of("world"))) {
    doc.fail_expected(r.pointer_of("world"), r.require("world"), "true (or an \"obstacle\" to hold to)");
  }
  r.finish();
  return target;
}

void resolve_target(const Document& doc, const std::vector<Obstacle>& obstacles, Target& target) {
  if (target.obstacle.empty()) return;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    if (obstacles[k].name == target.obstacle) {
      target.obstacle_index = static_cast<int>(k);
      return;
    }
    names.push_back(obstacles[k].name);
  }
  const std::optional<std::string> near = closest_match(target.obstacle, names);
  doc.fail(append_pointer(target.pointer, "obstacle"),
           "no obstacle is named '" + target.obstacle + "'" +
               (near            ? " (did you mean '" + *near + "'?)"
                : names.empty() ? " (the scene has no obstacles)"
                                : "; obstacles: " + quoted_list(names, " and ")));
}

}  // namespace weft::scene::detail

#include "weft/scene/read_sticky.hpp"

#include <algorithm>
#include <set>

#include "weft/scene/read_name.hpp"
#include "weft/scene/read_selection.hpp"

namespace weft::scene::detail {
namespace {

int find_cloth(ObjectReader& r, const std::vector<Cloth>& cloths) {
  const std::string name = r.string("cloth");
  std::vector<std::string> names;
  for (std::size_t k = 0; k < cloths.size(); ++k) {
    if (cloths[k].name == name) return static_cast<int>(k);
    names.push_back(cloths[k].name);
  }
  const std::optional<std::string> near = closest_match(name, names);
  r.document().fail(r.pointer_of("cloth"),
                    "no cloth is named '" + name + "'" +
                        (near ? " (did you mean '" + *near + "'?)" : "; cloths: " + quoted_list(names, " and ")));
}

std::vector<int> read_vertices(ObjectReader& zone, const Cloth& cloth) {
  ObjectReader r = zone.object("vertices", {"indices", "box", "uv_box"});
  const std::string kind = r.exactly_one_of({"indices", "box", "uv_box"});
  std::vector<int> vertices;
  if (kind == "indices") {
    vertices = read_index_selection(r.document(), r.require("indices"), r.pointer_of("indices"),
                                    static_cast<int>(cloth.positions.size()));
  } else if (kind == "box") {
    vertices = read_box_selection(r, "box", cloth.positions);
  } else {
    vertices = read_uv_selection(r, "uv_box", cloth.uvs);
  }
  r.finish();
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  return vertices;
}

StickyZone read_zone(const Document& doc, const nlohmann::json& value, const std::string& pointer, const Scene& scene,
                     std::vector<std::string>& warnings) {
  ObjectReader r(
      doc, value, pointer,
      {"name", "cloth", "vertices", "target", "frames", "fade_frames", "stiffness", "damping", "break_distance"});
  StickyZone zone;
  zone.pointer = pointer;
  zone.name = read_name(r);
  zone.cloth = find_cloth(r, scene.cloths);
  const Cloth& cloth = scene.cloths[zone.cloth];
  zone.vertices = read_vertices(r, cloth);
  // A pinned vertex already follows its pin; the zone leaves it to the pin and says so.
  std::set<int> pinned;
  for (const Pin& pin : cloth.pins) pinned.insert(pin.vertices.begin(), pin.vertices.end());
  const std::size_t selected = zone.vertices.size();
  zone.vertices.erase(
      std::remove_if(zone.vertices.begin(), zone.vertices.end(), [&](int v) { return pinned.count(v) > 0; }),
      zone.vertices.end());
  if (selected == 0) doc.fail(r.pointer_of("vertices"), "sticky zone '" + zone.name + "' selects no vertex");
  if (zone.vertices.empty())
    doc.fail(r.pointer_of("vertices"), "sticky zone '" + zone.name + "' selects only pinned vertices");
  if (zone.vertices.size() < selected)
    warnings.push_back(doc.message_at_key(r.pointer_of("vertices"),
                                          "warning: " + std::to_string(selected - zone.vertices.size()) +
                                              " selected vertices are pinned; the pins hold them, not the zone"));
  zone.target = read_target(doc, r.require("target"), r.pointer_of("target"));
  resolve_target(doc, scene.obstacles, zone.target);
  zone.first_frame = scene.frames.start;
  zone.last_frame = scene.frames.end;
  if (const nlohmann::json* frames = r.find("frames")) {
    const std::vector<int> f = read_integers(doc, *frames, r.pointer_of("frames"), 2);
    if (!(f[0] < f[1])) doc.fail_expected(r.pointer_of("frames"), *frames, "[first, last] with first < last");
    zone.first_frame = f[0];
    zone.last_frame = f[1];
  }
  zone.fade_frames = r.integer_or("fade_frames", 0, Range::at_least(0));
  if (2 * zone.fade_frames > zone.last_frame - zone.first_frame)
    doc.fail_expected(r.pointer_of("fade_frames"), *r.find("fade_frames"),
                      "at most " + std::to_string((zone.last_frame - zone.first_frame) / 2) + " (half the window of " +
                          std::to_string(zone.last_frame - zone.first_frame) + " frames)");
  zone.stiffness = r.number("stiffness", Range::greater(0.0));
  zone.damping = r.number_or("damping", 0.0, Range::at_least(0.0));
  zone.break_distance = r.number_or("break_distance", 0.0, Range::at_least(0.0));
  r.finish();
  return zone;
}

}  // namespace

std::vector<StickyZone> read_sticky_zones(ObjectReader& root, const Scene& scene, std::vector<std::string>& warnings) {
  const nlohmann::json* list = root.find("sticky_zones");
  if (list == nullptr) return {};
  const Document& doc = root.document();
  const std::string pointer = root.pointer_of("sticky_zones");
  read_array(doc, *list, pointer, "sticky zones");
  std::vector<StickyZone> zones;
  std::vector<NamedObject> names;
  for (std::size_t k = 0; k < list->size(); ++k) {
    zones.push_back(read_zone(doc, (*list)[k], append_pointer(pointer, std::to_string(k)), scene, warnings));
    names.push_back({zones.back().name, zones.back().pointer});
  }
  check_unique_names(doc, names, "sticky zone");
  return zones;
}

}  // namespace weft::scene::detail

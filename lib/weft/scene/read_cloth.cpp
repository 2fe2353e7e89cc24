#include "weft/scene/read_cloth.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "weft/core/error.hpp"
#include "weft/core/json_reader.hpp"
#include "weft/scene/grid.hpp"
#include "weft/scene/memory_estimate.hpp"
#include "weft/scene/mesh_import.hpp"
#include "weft/scene/presets.hpp"
#include "weft/scene/read_mesh_file.hpp"
#include "weft/scene/read_name.hpp"
#include "weft/scene/read_placement.hpp"
#include "weft/scene/read_selection.hpp"

namespace weft::scene::detail {

namespace {

// Adds the cloth's memory to the run's estimate, refused at `pointer` over the limit.
void charge_cloth(const Document& doc, const std::string& pointer, long long vertices, long long triangles) {
  doc.charge_memory(pointer, cloth_memory_bytes(double(vertices), double(triangles), doc.has_self_collision()),
                    "this cloth, " + std::to_string(vertices) + " vertices and " + std::to_string(triangles) +
                        " triangles" + (doc.has_self_collision() ? " with self-collision" : ""));
}

TriangleMesh read_grid(ObjectReader& mesh, std::string& source) {
  const Document& doc = mesh.document();
  ObjectReader grid = mesh.object("grid", {"size", "resolution"});
  const std::vector<double> size =
      read_numbers(doc, grid.require("size"), grid.pointer_of("size"), 2, Range::greater(0.0));
  const std::vector<int> n =
      read_integers(doc, grid.require("resolution"), grid.pointer_of("resolution"), 2, Range::at_least(2));
  grid.finish();
  const long long count = static_cast<long long>(n[0]) * n[1];
  if (count > kMaxGridVertices) {
    doc.fail(grid.pointer_of("resolution"), "expected at most " + std::to_string(kMaxGridVertices) +
                                                " vertices in all, got " + std::to_string(n[0]) + " x " +
                                                std::to_string(n[1]) + " = " + std::to_string(count));
  }
  source = "grid " + std::to_string(n[0]) + "x" + std::to_string(n[1]);
  charge_cloth(doc, grid.pointer_of("resolution"), count, 2LL * (n[0] - 1) * (n[1] - 1));
  return make_grid(size[0], size[1], n[0], n[1]);
}

std::vector<Pin> read_pins(const Document& doc, const nlohmann::json& value, const std::string& pointer,
                           const Vec3s& positions) {
  read_array(doc, value, pointer, "pins");
  std::vector<Pin> pins;
  std::map<int, std::string> pinned_by;  // vertex -> pointer of its pin
  for (std::size_t k = 0; k < value.size(); ++k) {
    Pin pin;
    pin.pointer = append_pointer(pointer, std::to_string(k));
    ObjectReader r(doc, value[k], pin.pointer, {"vertices", "box", "motion", "target"});
    if (r.exactly_one_of({"vertices", "box"}) == "box") {
      pin.vertices = read_box_selection(r, "box", positions);
    } else {
      pin.vertices = read_index_selection(doc, r.require("vertices"), r.pointer_of("vertices"),
                                          static_cast<int>(positions.size()));
    }
    std::sort(pin.vertices.begin(), pin.vertices.end());
    pin.vertices.erase(std::unique(pin.vertices.begin(), pin.vertices.end()), pin.vertices.end());
    if (pin.vertices.empty()) doc.fail(pin.pointer, "pin selects no vertex");
    // One vertex, one prescribed path: two pins on a vertex would ask for two motions.
    for (int v : pin.vertices) {
      const auto inserted = pinned_by.emplace(v, pin.pointer);
      if (!inserted.second) {
        doc.fail(pin.pointer, "vertex " + std::to_string(v) + " is already pinned by " + inserted.first->second);
      }
    }
    if (const nlohmann::json* target = r.find("target")) pin.target = read_target(doc, *target, r.pointer_of("target"));
    if (const nlohmann::json* motion = r.find("motion")) {
      // An obstacle already moves the pin; keyframes on top would be a second motion.
      if (!pin.target.obstacle.empty())
        doc.fail(r.pointer_of("motion"), "a pin that rides on obstacle '" + pin.target.obstacle + "' takes no motion");
      pin.motion = read_motion(doc, *motion, r.pointer_of("motion"));
    }
    r.finish();
    pins.push_back(std::move(pin));
  }
  return pins;
}

// A placed cloth too large for its arithmetic, or with triangles whose area underflows, is refused at the key that
// sized it (a transform's scale if given, else the grid's size or the file), instead of as a "zero area" later.
void check_placed_size(const Document& doc, const Cloth& cloth, const std::string& size_pointer) {
  for (std::size_t v = 0; v < cloth.positions.size(); ++v) {
    const Vec3& x = cloth.positions[v];
    if (!(x.cwiseAbs().maxCoeff() <= kMaxCoordinate)) {
      std::ostringstream s;
      s.precision(3);
      s << "expected a cloth within " << kMaxCoordinate << " m of the origin on each axis, got vertex " << v << " at ("
        << x.x() << ", " << x.y() << ", " << x.z() << ")";
      doc.fail(size_pointer, s.str());
    }
  }
  for (std::size_t f = 0; f < cloth.triangles.size(); ++f) {
    const Tri& t = cloth.triangles[f];
    const Vec3& a = cloth.positions[t[0]];
    const double area = 0.5 * (cloth.positions[t[1]] - a).cross(cloth.positions[t[2]] - a).norm();
    if (!(area > 0.0)) {
      doc.fail(size_pointer, "expected a size at which every triangle has an area > 0 m^2, got triangle " +
                                 std::to_string(f) + " (vertices " + std::to_string(t[0]) + ", " +
                                 std::to_string(t[1]) + ", " + std::to_string(t[2]) + ") with area " +
                                 format_number(area) + " m^2");
    }
  }
}

}  // namespace

Material read_material(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  ObjectReader r(doc, value, pointer,
                 {"preset", "density", "stretch_stiffness", "shear_stiffness", "bending_stiffness", "damping",
                  "friction", "thickness"});
  Material m;
  m.damping = kDefaultDamping;
  m.friction = kDefaultFriction;
  if (const nlohmann::json* preset = r.find("preset")) {
    const std::string name = read_string(doc, *preset, r.pointer_of("preset"));
    const std::optional<Material> found = find_preset(name);
    if (!found) doc.fail_expected(r.pointer_of("preset"), *preset, "one of " + quoted_list(preset_names()));
    m = *found;
  }
  // Measured quantities: required unless a preset gives them; explicit keys override the preset.
  const bool has_preset = !m.preset.empty();
  const auto measured = [&](const std::string& key, double& field, const Range& range) {
    field = has_preset ? r.number_or(key, field, range) : r.number(key, range);
  };
  measured("density", m.density, Range::greater(0.0));
  measured("stretch_stiffness", m.stretch_stiffness, Range::greater(0.0));
  measured("shear_stiffness", m.shear_stiffness, Range::greater(0.0));
  measured("bending_stiffness", m.bending_stiffness, Range::at_least(0.0));
  m.damping = r.number_or("damping", m.damping, Range::at_least(0.0));
  m.friction = r.number_or("friction", m.friction, Range::at_least(0.0));
  measured("thickness", m.thickness, Range::greater(0.0));
  r.finish();
  return m;
}

Cloth read_cloth(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  ObjectReader r(doc, value, pointer, {"name", "mesh", "transform", "material", "pins"});
  Cloth cloth;
  cloth.pointer = pointer;
  cloth.name = read_name(r);

  ObjectReader mesh = r.object("mesh", {"grid", "file"});
  TriangleMesh local;
  if (mesh.exactly_one_of({"grid", "file"}) == "grid") {
    local = read_grid(mesh, cloth.source);
  } else {
    local = read_mesh_file(mesh, cloth.source);
    charge_cloth(doc, mesh.pointer_of("file"), static_cast<long long>(local.positions.size()),
                 static_cast<long long>(local.triangles.size()));
  }
  mesh.finish();

  const Placement placement = read_transform(doc, r.find("transform"), r.pointer_of("transform"));
  cloth.positions.reserve(local.positions.size());
  for (const Vec3& x : local.positions) cloth.positions.push_back(placement.apply(x));
  cloth.triangles = std::move(local.triangles);
  cloth.uvs = std::move(local.uvs);
  cloth.warp_direction = placement.rotation * Vec3::UnitX();
  const nlohmann::json* transform = r.find("transform");
  const bool has_scale = transform != nullptr && transform->is_object() && transform->contains("scale");
  const bool has_translate = transform != nullptr && transform->is_object() && transform->contains("translate");
  const std::string sized_by = mesh.has("grid") ? mesh.pointer_of("grid") + "/size" : mesh.pointer_of("file");
  check_placed_size(doc, cloth,
                    has_scale       ? r.pointer_of("transform") + "/scale"
                    : has_translate ? r.pointer_of("transform") + "/translate"
                                    : sized_by);

  cloth.material = read_material(doc, r.require("material"), r.pointer_of("material"));
  if (const nlohmann::json* pins = r.find("pins")) {
    cloth.pins = read_pins(doc, *pins, r.pointer_of("pins"), cloth.positions);
  }
  r.finish();
  return cloth;
}

}  // namespace weft::scene::detail

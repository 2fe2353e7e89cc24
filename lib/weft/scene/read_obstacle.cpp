#include "weft/scene/read_obstacle.hpp"

#include "weft/scene/json_reader.hpp"
#include "weft/scene/read_mesh_file.hpp"
#include "weft/scene/read_name.hpp"
#include "weft/scene/read_placement.hpp"

namespace weft::scene::detail {

namespace {

Shape read_shape(ObjectReader& obstacle) {
  const Document& doc = obstacle.document();
  ObjectReader r = obstacle.object("shape", {"sphere", "plane", "box", "mesh"});
  Shape shape;
  const std::string kind = r.exactly_one_of({"sphere", "plane", "box", "mesh"});
  if (kind == "sphere") {
    ObjectReader sphere = r.object("sphere", {"radius"});
    shape.kind = Shape::Kind::kSphere;
    shape.radius = sphere.number("radius", Range::greater(0.0));
    sphere.finish();
  } else if (kind == "plane") {
    ObjectReader plane = r.object("plane", {});  // local y = 0, normal +y: nothing to choose
    shape.kind = Shape::Kind::kPlane;
    plane.finish();
  } else if (kind == "mesh") {
    ObjectReader mesh = r.object("mesh", {"file", "voxel_size", "half_width"});
    shape.kind = Shape::Kind::kMesh;
    const TriangleMesh m = read_mesh_file(mesh, shape.file);
    shape.vertices = m.positions;
    shape.triangles = m.triangles;
    shape.voxel_size = mesh.number_or("voxel_size", 0.0, Range::greater(0.0));
    shape.half_width = mesh.number_or("half_width", 3.0, Range::at_least(1.0));
    mesh.finish();
  } else {
    ObjectReader box = r.object("box", {"size"});
    shape.kind = Shape::Kind::kBox;
    const std::vector<double> size =
        read_numbers(doc, box.require("size"), box.pointer_of("size"), 3, Range::greater(0.0));
    shape.size = Vec3(size[0], size[1], size[2]);
    box.finish();
  }
  r.finish();
  return shape;
}

}  // namespace

Obstacle read_obstacle(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  ObjectReader r(doc, value, pointer, {"name", "shape", "transform", "motion", "friction", "tau"});
  Obstacle obstacle;
  obstacle.pointer = pointer;
  obstacle.name = read_name(r);
  obstacle.shape = read_shape(r);
  const Placement placement = read_transform(doc, r.find("transform"), r.pointer_of("transform"));
  obstacle.placement.rotation = placement.rotation;
  obstacle.placement.translation = placement.translation;
  // A rigid Pose has no scale: it goes into the shape's dimensions (a plane has none).
  obstacle.shape.radius *= placement.scale;
  obstacle.shape.size *= placement.scale;
  for (Vec3& v : obstacle.shape.vertices) v *= placement.scale;
  if (const nlohmann::json* motion = r.find("motion")) {
    obstacle.motion = read_motion(doc, *motion, r.pointer_of("motion"));
  }
  obstacle.friction = r.optional_number("friction", Range::at_least(0.0));
  obstacle.tau = r.optional_number("tau", Range::greater(0.0));
  r.finish();
  return obstacle;
}

}  // namespace weft::scene::detail

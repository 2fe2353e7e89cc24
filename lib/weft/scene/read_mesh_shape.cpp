#include "weft/scene/read_mesh_shape.hpp"

#include <cstdio>
#include <filesystem>
#include <regex>

#include "weft/core/error.hpp"
#include "weft/scene/memory_estimate.hpp"
#include "weft/scene/mesh_import.hpp"
#include "weft/scene/mesh_topology.hpp"
#include "weft/scene/read_mesh_file.hpp"

namespace weft::scene::detail {
namespace {

void read_skinned(ObjectReader& mesh, Shape& shape) {
  const Document& doc = mesh.document();
  const std::string file_pointer = mesh.pointer_of("file");
  shape.file = read_string(doc, mesh.require("file"), file_pointer);
  ObjectReader a = mesh.object("animation", {"name", "index", "offset", "speed"});
  character::AnimationChoice choice;
  if (a.has("name") && a.has("index"))
    doc.fail(a.pointer(), "give the animation by \"name\" or by \"index\", not both");
  choice.name = a.string_or("name", "");
  choice.index = a.integer_or("index", 0, Range::at_least(0));
  choice.offset = a.number_or("offset", 0.0);
  choice.speed = a.number_or("speed", 1.0);
  a.finish();
  shape.skin = load_asset(doc, shape.file, file_pointer, a.pointer(), "", [&](const std::string& path) {
    return std::make_shared<const character::SkinnedMesh>(character::SkinnedMesh::load(path, choice));
  });
  shape.vertices.clear();
  shape.skin->positions(0.0, shape.vertices);
  shape.triangles = shape.skin->triangles();
}

// "%04d" or "%d", exactly once: the frame number.
std::string frame_file(const std::string& pattern, int frame) {
  char buffer[4096];
  std::snprintf(buffer, sizeof buffer, pattern.c_str(), frame);
  return buffer;
}

void read_sequence(ObjectReader& mesh, const Frames& frames, Shape& shape) {
  const Document& doc = mesh.document();
  const std::string pointer = mesh.pointer_of("pattern");
  shape.file = read_string(doc, mesh.require("pattern"), pointer);
  static const std::regex one_number("^[^%]*%0?[0-9]*d[^%]*$");
  if (!std::regex_match(shape.file, one_number) || shape.file.size() > 2000)
    doc.fail(pointer,
             "expected a file pattern with one frame number field such as %04d or %d, got '" + shape.file + "'");
  for (int f = frames.start; f <= frames.end; ++f) {
    const std::string file = frame_file(shape.file, f);
    TriangleMesh m = load_asset(doc, file, pointer, pointer, "frame " + std::to_string(f) + ": ",
                                [](const std::string& path) { return import_mesh(path); });
    if (f == frames.start) {
      shape.triangles = m.triangles;
      // Every frame's positions are kept: refuse before reading the rest when they would not fit.
      const double count = double(frames.end) - frames.start + 1.0;
      const double bytes = 24.0 * double(m.positions.size()) * count;
      const std::string problem = doc.passing_memory_problem(
          bytes, "this sequence, " + std::to_string(static_cast<long long>(count)) + " files of " +
                     std::to_string(m.positions.size()) + " vertices: about " + format_bytes(bytes));
      if (!problem.empty()) doc.fail(pointer, problem);
    } else if (m.triangles != shape.triangles || m.positions.size() != shape.sequence.front().size()) {
      doc.fail(pointer, "frame " + std::to_string(f) + ": mesh '" + file + "' has " +
                            std::to_string(m.positions.size()) + " vertices and " + std::to_string(m.triangles.size()) +
                            " triangles in a different order or number than the first file of the sequence (" +
                            std::to_string(shape.sequence.front().size()) + " vertices, " +
                            std::to_string(shape.triangles.size()) + " triangles); a sequence keeps its topology");
    }
    shape.sequence.push_back(std::move(m.positions));
  }
  shape.vertices = shape.sequence.front();
}

// Returns whether holes are to be capped.
bool read_sdf(ObjectReader& mesh, Shape& shape) {
  const nlohmann::json* value = mesh.find("sdf");
  if (value == nullptr) return false;
  ObjectReader sdf(mesh.document(), *value, mesh.pointer_of("sdf"), {"voxel_size", "half_width", "cap_holes"});
  shape.voxel_size = sdf.number_or("voxel_size", 0.0, Range::greater(0.0));
  shape.half_width = sdf.number_or("half_width", 0.0, Range::at_least(1.0));
  const bool cap = sdf.boolean_or("cap_holes", false);
  sdf.finish();
  return cap;
}

void cap(Shape& shape) {
  const CappedHoles capped = cap_holes(shape.triangles, static_cast<int>(shape.vertices.size()));
  shape.triangles = capped.triangles;
  shape.cap_loops = capped.loops;
  append_cap_vertices(shape.cap_loops, shape.vertices);
  for (Vec3s& frame : shape.sequence) append_cap_vertices(shape.cap_loops, frame);
}

}  // namespace

void read_mesh_shape(ObjectReader& mesh, const Frames& frames, Shape& shape, std::vector<std::string>& warnings) {
  shape.kind = Shape::Kind::kMesh;
  const std::string source = mesh.exactly_one_of({"file", "pattern"});
  if (source == "pattern") {
    read_sequence(mesh, frames, shape);
  } else if (mesh.has("animation")) {
    read_skinned(mesh, shape);
  } else {
    const TriangleMesh m = read_mesh_file(mesh, shape.file);
    shape.vertices = m.positions;
    shape.triangles = m.triangles;
  }
  if (read_sdf(mesh, shape)) cap(shape);
  const EdgeUse edges = count_edge_uses(shape.triangles);
  if (!edges.is_closed()) {
    warnings.push_back(mesh.document().message_at_value(
        mesh.pointer_of(source),
        "warning: mesh '" + shape.file + "' is not closed" +
            (shape.cap_loops.empty() ? "" : " after capping its holes") + " (" + std::to_string(edges.boundary) +
            " boundary and " + std::to_string(edges.non_manifold) +
            " non-manifold edges): the parts that are open get an unsigned field, so cloth is kept its thickness "
            "away from either side of them and cannot be pushed out from inside" +
            (shape.cap_loops.empty() ? std::string("; \"sdf\": {\"cap_holes\": true} closes simple holes") : "")));
  }
}

}  // namespace weft::scene::detail

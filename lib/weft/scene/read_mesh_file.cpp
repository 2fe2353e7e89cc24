#include "weft/scene/read_mesh_file.hpp"

#include <filesystem>

#include "weft/core/error.hpp"
#include "weft/scene/mesh_import.hpp"

namespace weft::scene::detail {

TriangleMesh read_mesh_file(ObjectReader& mesh, std::string& source) {
  const Document& doc = mesh.document();
  const std::string pointer = mesh.pointer_of("file");
  const std::string file = read_string(doc, mesh.require("file"), pointer);
  const std::filesystem::path written(file);
  const std::string resolved =
      written.is_absolute() ? file : (std::filesystem::path(doc.base_dir()) / written).lexically_normal().string();
  source = file;
  try {
    return import_mesh(resolved);
  } catch (const IoError& e) {
    throw IoError(doc.message_at_value(pointer, "cannot read mesh '" + file + "' (" + resolved + "): " + e.what()));
  } catch (const InputError& e) {
    throw InputError(doc.message_at_value(pointer, "mesh '" + file + "': " + e.what()));
  }
}

}  // namespace weft::scene::detail

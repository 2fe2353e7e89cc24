#include "weft/scene/read_mesh_file.hpp"

#include <filesystem>

#include "weft/core/error.hpp"
#include "weft/scene/mesh_import.hpp"

namespace weft::scene::detail {

std::string resolve_asset(const Document& doc, const std::string& file) {
  const std::filesystem::path written(file);
  return written.is_absolute() ? file : (std::filesystem::path(doc.base_dir()) / written).lexically_normal().string();
}

TriangleMesh read_mesh_file(ObjectReader& mesh, std::string& source) {
  const Document& doc = mesh.document();
  const std::string pointer = mesh.pointer_of("file");
  source = read_string(doc, mesh.require("file"), pointer);
  return load_asset(doc, source, pointer, pointer, "", [](const std::string& path) { return import_mesh(path); });
}

}  // namespace weft::scene::detail

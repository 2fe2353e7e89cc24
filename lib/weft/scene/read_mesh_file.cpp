#include "weft/scene/read_mesh_file.hpp"

#include <filesystem>

#include "weft/core/error.hpp"
#include "weft/scene/memory_estimate.hpp"
#include "weft/scene/mesh_import.hpp"

namespace weft::scene::detail {

std::string resolve_asset(const Document& doc, const std::string& file) {
  const std::filesystem::path written(file);
  return written.is_absolute() ? file : (std::filesystem::path(doc.base_dir()) / written).lexically_normal().string();
}

void check_import_memory(const Document& doc, const std::string& resolved) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(resolved, ec);
  if (ec) return;
  const double bytes = kImportBytesPerFileByte * double(size);
  const std::string problem = doc.passing_memory_problem(
      bytes, "importing this file of " + format_bytes(double(size)) + " takes about " + format_bytes(bytes));
  if (!problem.empty()) throw InputError(problem);
}

TriangleMesh read_mesh_file(ObjectReader& mesh, std::string& source) {
  const Document& doc = mesh.document();
  const std::string pointer = mesh.pointer_of("file");
  source = read_string(doc, mesh.require("file"), pointer);
  return load_asset(doc, source, pointer, pointer, "", [](const std::string& path) { return import_mesh(path); });
}

}  // namespace weft::scene::detail

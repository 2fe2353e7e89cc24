#pragma once
// Mesh files named in a scene (cloths and obstacles): resolved against the scene's folder, imported, and
// errors located at the JSON value.
#include <string>

#include "weft/core/error.hpp"
#include "weft/core/json_reader.hpp"
#include "weft/scene/triangle_mesh.hpp"

namespace weft::scene::detail {

/// Reads `file` of the object `mesh`; `source` gets the path as written. IoError when the file cannot be read,
/// InputError for bad content, both at the value's line:column.
TriangleMesh read_mesh_file(ObjectReader& mesh, std::string& source);

/// `file` as written in the scene, resolved against the scene's folder unless it is absolute.
std::string resolve_asset(const Document& doc, const std::string& file);

/// Throws InputError (plain, for load_asset to locate) when importing the file at `resolved` would take the run's
/// memory estimate past the limit; nothing when it cannot be stat()ed (the import says why).
void check_import_memory(const Document& doc, const std::string& resolved);

/// Returns `load(resolved path of file)`, with its errors located and naming the asset: an IoError as "cannot read
/// mesh 'file' (resolved): why" at `io_pointer`, an InputError as "mesh 'file': why" at `input_pointer`, each after
/// `prefix` (e.g. "frame 3: "). Refused first when its import would not fit in memory (check_import_memory).
template <class Load>
auto load_asset(const Document& doc, const std::string& file, const std::string& io_pointer,
                const std::string& input_pointer, const std::string& prefix, Load&& load) {
  const std::string resolved = resolve_asset(doc, file);
  doc.note_asset(resolved);
  try {
    check_import_memory(doc, resolved);
    return load(resolved);
  } catch (const IoError& e) {
    throw IoError(
        doc.message_at_value(io_pointer, prefix + "cannot read mesh '" + file + "' (" + resolved + "): " + e.what()));
  } catch (const InputError& e) {
    throw InputError(doc.message_at_value(input_pointer, prefix + "mesh '" + file + "': " + e.what()));
  }
}

}  // namespace weft::scene::detail

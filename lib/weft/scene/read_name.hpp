#pragma once
// Names of cloths and obstacles: they become file names and HDF5 group names, so their characters are limited.
#include <string>
#include <vector>

#include "weft/scene/json_reader.hpp"

namespace weft::scene::detail {

/// Reads the required "name" of `object`: [A-Za-z0-9_.-]+, other than "." and "..".
std::string read_name(ObjectReader& object);

/// A name and the JSON pointer of the object it names.
struct NamedObject {
  std::string name;
  std::string pointer;
};

/// Throws InputError at the second of two objects with the same name; `kind` is "cloth" or "obstacle".
void check_unique_names(const Document& doc, const std::vector<NamedObject>& objects, const std::string& kind);

}  // namespace weft::scene::detail

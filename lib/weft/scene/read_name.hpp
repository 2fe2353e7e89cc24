#pragma once
// Names of cloths and obstacles: they become file names and HDF5 group names, so their characters are limited.
#include <string>
#include <vector>

#include "weft/core/json_reader.hpp"

namespace weft::scene::detail {

/// Longest name: the OBJ output <name>.<frame>.obj must fit a file name (NAME_MAX, 255 bytes) with any frame number
/// (at most 9 characters, "-10000000") and ".obj": 255 - 1 - 9 - 4 = 241, rounded down.
inline constexpr std::size_t kMaxNameLength = 240;

/// Reads the required "name" of `object`: 1 to kMaxNameLength of [A-Za-z0-9_.-], not "." or "..".
std::string read_name(ObjectReader& object);

/// A name and the JSON pointer of the object it names.
struct NamedObject {
  std::string name;
  std::string pointer;
};

/// Throws InputError at the second of two objects with the same name; `kind` is "cloth" or "obstacle".
void check_unique_names(const Document& doc, const std::vector<NamedObject>& objects, const std::string& kind);

}  // namespace weft::scene::detail

#include "weft/scene/read_name.hpp"

#include <unordered_map>

namespace weft::scene::detail {

namespace {

bool is_name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
}

}  // namespace

std::string read_name(ObjectReader& object) {
  const std::string name = object.string("name");
  bool is_valid = name != "." && name != "..";  // they mean "this" and "parent" in paths and in HDF5
  for (char c : name) is_valid = is_valid && is_name_character(c);
  if (!is_valid) {
    const std::string pointer = object.pointer_of("name");
    object.document().fail_expected(pointer, name,
                                    "a name of letters, digits, '_', '.' and '-' (it names files), other than "
                                    "'.' and '..'");
  }
  if (name.size() > kMaxNameLength) {
    object.document().fail(object.pointer_of("name"), "expected a name of at most " + std::to_string(kMaxNameLength) +
                                                          " characters (it names files such as <name>.<frame>.obj), "
                                                          "got " +
                                                          std::to_string(name.size()) + " characters");
  }
  return name;
}

void check_unique_names(const Document& doc, const std::vector<NamedObject>& objects, const std::string& kind) {
  std::unordered_map<std::string, std::string> first_use;
  for (const NamedObject& o : objects) {
    const auto inserted = first_use.emplace(o.name, o.pointer);
    if (!inserted.second) {
      doc.fail(append_pointer(o.pointer, "name"), "expected a name no other " + kind + " has, got \"" + o.name +
                                                      "\" (the name of " + inserted.first->second + ")");
    }
  }
}

}  // namespace weft::scene::detail

#pragma once
// A parsed scene text with its source map: the one place that formats "file:line:column: pointer: message".
#include <nlohmann/json.hpp>
#include <string>

#include "weft/scene/source_map.hpp"

namespace weft::scene::detail {

/// A JSON text, parsed and mapped, that turns a JSON pointer into a compiler-style InputError.
class Document {
 public:
  /// Parses `text`; throws InputError on a syntax error, an overflowing number or a repeated key.
  Document(std::string text, std::string path, std::string base_dir);

  /// The parsed document.
  const nlohmann::json& root() const { return root_; }
  /// The scene path as given, for messages.
  const std::string& path() const { return path_; }
  /// Directory that relative asset paths resolve against.
  const std::string& base_dir() const { return base_dir_; }
  /// Where the text is mapped.
  const SourceMap& source_map() const { return map_; }

  /// "path:line:column: pointer: message" with the location of the value at `pointer`.
  std::string message_at_value(const std::string& pointer, const std::string& message) const;
  /// Same, located at the member's key (for unknown and repeated keys).
  std::string message_at_key(const std::string& pointer, const std::string& message) const;
  /// Same, with an explicit location (a missing key is reported at its parent object).
  std::string message_at(TextLocation where, const std::string& pointer, const std::string& message) const;

  /// Throws InputError located at the value at `pointer`.
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const;
  /// Throws InputError "expected <expected>, got <what value is>", located at the value.
  [[noreturn]] void fail_expected(const std::string& pointer, const nlohmann::json& value,
                                  const std::string& expected) const;
  /// A short description of `value` for "got ...": numbers as written, strings quoted, "an object", ...
  std::string describe(const std::string& pointer, const nlohmann::json& value) const;

  /// Records a file the scene reads (resolved path), once, in reading order; the loader lists them in Scene::assets.
  void note_asset(const std::string& resolved) const;
  const std::vector<std::string>& assets() const { return assets_; }

 private:
  mutable std::vector<std::string> assets_;
  std::string path_;
  std::string base_dir_;
  nlohmann::json root_;
  SourceMap map_;
};

/// The reason part of a nlohmann exception message, without its "[json.exception...] parse error at ...: " prefix.
std::string nlohmann_reason(const std::string& what);

}  // namespace weft::scene::detail

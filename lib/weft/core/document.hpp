#pragma once
// A parsed JSON text (a scene, a suite) with its source map: the one place that formats
// "file:line:column: pointer: message".
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "weft/core/memory_limit.hpp"
#include "weft/core/source_map.hpp"

namespace weft {

/// A JSON text, parsed and mapped, that turns a JSON pointer into a compiler-style InputError.
class Document {
 public:
  /// Parses `text`; throws InputError on a syntax error, an overflowing number or a repeated key.
  Document(std::string text, std::string path, std::string base_dir);

  /// The parsed document.
  const nlohmann::json& root() const { return root_; }
  /// The file path as given, for messages.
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

  /// Records a file the text refers to (resolved path), once, in reading order; the scene loader lists them in
  /// Scene::assets.
  void note_asset(const std::string& resolved) const;
  const std::vector<std::string>& assets() const { return assets_; }

  /// Sets the memory a run may take, whether the scene has self-collision (it costs memory per cloth element), and
  /// adds `base_bytes`, what a run holds beyond what is charged, to the estimate.
  void set_memory(const MemoryLimit& limit, bool self_collision, double base_bytes);
  /// Whether the scene has self-collision, for estimates of what it will hold.
  bool has_self_collision() const { return has_self_collision_; }
  /// Adds `bytes` (what `what` will hold, e.g. "cloth 'shirt': 4096 vertices, 8000 triangles") to the run's estimate;
  /// throws InputError at `pointer` when the total passes the limit. Called before the allocation it estimates.
  void charge_memory(const std::string& pointer, double bytes, const std::string& what) const;
  /// Why `bytes` held for a while (an import) on top of the estimate would pass the limit; empty if they fit.
  std::string passing_memory_problem(double bytes, const std::string& what) const;

 private:
  std::string memory_problem(double total, const std::string& what) const;

  mutable std::vector<std::string> assets_;
  MemoryLimit memory_limit_{std::numeric_limits<double>::infinity(), "no limit"};
  bool has_self_collision_ = false;
  mutable double memory_bytes_ = 0.0;
  std::string path_;
  std::string base_dir_;
  nlohmann::json root_;
  SourceMap map_;
};

/// The reason part of a nlohmann exception message, without its "[json.exception...] parse error at ...: " prefix.
std::string nlohmann_reason(const std::string& what);

}  // namespace weft

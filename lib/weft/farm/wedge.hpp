#pragma once
// Parameter wedges: one scene per combination of values set at JSON pointers (RFC 6901) into a scene, each
// validated like any scene, and the manifest (DIR/wedge.json) listing every variant and its values.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace weft::farm {

/// One `--set POINTER=V1,V2,...`.
struct WedgeSet {
  std::string pointer;              ///< e.g. /cloths/0/material/bending_stiffness
  std::vector<std::string> values;  ///< as typed
};

/// "POINTER=V1,V2,..." -> WedgeSet; InputError "wedge: --set '...': expected POINTER=V1,V2,..." otherwise.
WedgeSet parse_wedge_set(const std::string& text);

/// One combination.
struct WedgeVariant {
  std::string name;                                                  ///< v<k>_<key>-<value>...; its file is <name>.json
  nlohmann::ordered_json values = nlohmann::ordered_json::object();  ///< pointer -> value
  std::string text;                                                  ///< the variant scene (asset paths absolute)
};

struct Wedge {
  std::string scene;  ///< the source scene, absolute
  std::vector<WedgeSet> sets;
  std::vector<WedgeVariant> variants;  ///< the cartesian product, the last set varying fastest
};

/// Builds every variant of `scene_path` (text `scene_text`) and loads each through the scene reader. A pointer
/// must name a value of the scene as written, or a key absent from an object the scene has (then the scene reader
/// decides whether it takes that key). A value must have the type of the value it replaces: a number for a number,
/// true/false for a boolean; for a string the text as typed (or a quoted JSON string). Arrays and objects are set
/// element by element. InputError naming the pointer (and the variant when the reader rejects it).
Wedge expand_wedge(const std::string& scene_path, const std::string& scene_text, const std::vector<WedgeSet>& sets);

/// DIR/wedge.json.
std::string wedge_manifest_path(const std::string& dir);

/// Writes the variant scenes DIR/<name>.json, then the manifest DIR/wedge.json atomically, last: a failure leaves
/// no manifest (an older one is removed first).
void write_wedge(const Wedge& wedge, const std::string& dir);

/// `weft wedge`: parses each "POINTER=V1,V2,..." of `sets`, reads and expands the scene at `scene_path` and writes
/// the wedge to `dir` (write_wedge); returns it.
Wedge make_wedge(const std::string& scene_path, const std::vector<std::string>& sets, const std::string& dir);

/// A wedge manifest as read back.
struct WedgeManifest {
  std::string scene;                  ///< the source scene
  std::vector<std::string> pointers;  ///< of the sets, in order
  struct Variant {
    std::string name;
    std::string scene;  ///< absolute
    nlohmann::json values;
  };
  std::vector<Variant> variants;
};

/// Reads DIR/wedge.json (`path`); InputError when it is not a wedge manifest.
WedgeManifest read_wedge_manifest(const std::string& path, const nlohmann::json& j);

}  // namespace weft::farm

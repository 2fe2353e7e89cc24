#include "weft/farm/wedge.hpp"

#include <filesystem>
#include <functional>

#include "weft/cache/ensure_directory.hpp"
#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"
#include "weft/core/json_reader.hpp"
#include "weft/farm/job.hpp"
#include "weft/scene/asset_paths.hpp"
#include "weft/scene/load.hpp"
#include "weft/scene/read_text_file.hpp"

namespace weft::farm {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

std::string type_of(const Json& v) {
  if (v.is_number()) return "a number";
  if (v.is_boolean()) return "true or false";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

// The value of `text` for a key that holds `existing` (nullptr: the key is new): the existing value's type.
Json parse_value(const std::string& pointer, const std::string& text, const Json* existing) {
  const Json parsed = Json::parse(text, nullptr, false);
  const bool is_json = !parsed.is_discarded();
  if (existing == nullptr) return is_json && parsed.is_primitive() ? parsed : Json(text);
  if (existing->is_string()) return is_json && parsed.is_string() ? parsed : Json(text);
  if (existing->is_number()) {
    if (is_json && parsed.is_number()) return parsed;
  } else if (existing->is_boolean()) {
    if (is_json && parsed.is_boolean()) return parsed;
  } else {
    throw InputError("wedge: " + pointer + ": the scene has " + type_of(*existing) +
                     " here; set its elements or members one by one, e.g. " + pointer +
                     (existing->is_array() ? "/0" : "/<key>") + "=...");
  }
  throw InputError("wedge: " + pointer + ": expected " + type_of(*existing) + " (as the scene has " + existing->dump() +
                   "), got '" + text + "'");
}

// Whether the pointer names a value of `scene`; when not, InputError unless only its last key is missing from an
// object the scene has (then returns false).
bool check_pointer(const Json& scene, const Json::json_pointer& pointer, const std::string& text,
                   const std::string& path) {
  const Json* at = &scene;
  std::string prefix;
  const std::vector<std::string> tokens = [&] {
    std::vector<std::string> t;
    for (Json::json_pointer p = pointer; !p.empty(); p = p.parent_pointer()) t.insert(t.begin(), p.back());
    return t;
  }();
  if (tokens.empty()) throw InputError("wedge: '" + text + "': the whole scene cannot be wedged; name a value in it");
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const std::string& token = tokens[k];
    const bool is_last = k + 1 == tokens.size();
    prefix += "/" + token;
    if (at->is_object()) {
      if (!at->contains(token)) {
        if (is_last) return false;
        std::vector<std::string> keys;
        for (const auto& item : at->items()) keys.push_back(item.key());
        const auto suggestion = closest_match(token, keys);
        throw InputError("wedge: " + prefix + ": no such key in " + path +
                         (suggestion ? " (did you mean '" + *suggestion + "'?)" : ""));
      }
      at = &(*at)[token];
    } else if (at->is_array()) {
      const bool is_index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos &&
                            token.size() < 9 && (token == "0" || token[0] != '0');
      if (!is_index || std::stoul(token) >= at->size())
        throw InputError("wedge: " + prefix + ": no such element in " + path + " (the array has " +
                         std::to_string(at->size()) + (at->size() == 1 ? " element" : " elements") + ")");
      at = &(*at)[std::stoul(token)];
    } else {
      throw InputError("wedge: " + prefix + ": no such key in " + path + " (" + prefix.substr(0, prefix.rfind('/')) +
                       " is " + type_of(*at) + ")");
    }
  }
  return true;
}

// "path:line:column: /pointer: message" -> "/pointer: message".
std::string without_location(const std::string& message) {
  const auto at = message.find(": ");
  return at == std::string::npos ? message : message.substr(at + 2);
}

std::string value_text(const std::string& text) {
  std::string t = trim(text);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

}  // namespace

WedgeSet parse_wedge_set(const std::string& text) {
  const auto eq = text.find('=');
  const auto bad = [&](const std::string& why) {
    return InputError("wedge: --set '" + text + "': " + why + "; expected POINTER=V1,V2,... such as " +
                      "/cloths/0/material/bending_stiffness=1e-6,1e-5");
  };
  if (eq == std::string::npos) throw bad("no '='");
  WedgeSet set;
  set.pointer = trim(text.substr(0, eq));
  if (set.pointer.empty() || set.pointer[0] != '/') throw bad("the pointer must start with '/'");
  try {
    (void)Json::json_pointer(set.pointer);
  } catch (const Json::exception& e) {
    throw bad("not a JSON pointer (" + std::string(e.what()) + ")");
  }
  std::string rest = text.substr(eq + 1);
  for (std::size_t start = 0;;) {
    const auto comma = rest.find(',', start);
    const std::string v = trim(rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (v.empty()) throw bad("an empty value");
    set.values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return set;
}

Wedge expand_wedge(const std::string& scene_path, const std::string& scene_text, const std::vector<WedgeSet>& sets) {
  if (sets.empty()) throw InputError("wedge: give at least one --set POINTER=V1,V2,...");
  const Json scene = Json::parse(scene_text, nullptr, false);
  if (scene.is_discarded() || !scene.is_object()) {
    // Let the scene reader say where the text is wrong.
    (void)scene::load_scene_text(scene_text, scene_path, fs::path(scene_path).parent_path().string());
    throw InputError(scene_path + ": expected a scene object");
  }
  Wedge wedge;
  wedge.scene = fs::absolute(scene_path).lexically_normal().string();
  wedge.sets = sets;
  // Every value typed against the scene before any combination is built.
  std::vector<std::vector<Json>> values(sets.size());
  std::vector<Json::json_pointer> pointers;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    for (std::size_t t = 0; t < s; ++t)
      if (sets[t].pointer == sets[s].pointer) throw InputError("wedge: " + sets[s].pointer + ": set twice");
    pointers.emplace_back(sets[s].pointer);
    const bool exists = check_pointer(scene, pointers.back(), sets[s].pointer, scene_path);
    for (const std::string& v : sets[s].values)
      values[s].push_back(parse_value(sets[s].pointer, v, exists ? &scene.at(pointers.back()) : nullptr));
  }
  std::size_t count = 1;
  for (const auto& v : values) count *= v.size();
  const int width = int(std::to_string(count - 1).size());
  const std::string base_dir = fs::path(wedge.scene).parent_path().string();
  for (std::size_t k = 0; k < count; ++k) {
    WedgeVariant variant;
    std::string index = std::to_string(k);
    variant.name = "v" + std::string(std::size_t(width) - index.size(), '0') + index;
    Json j = scene;
    std::size_t rest = k;
    std::vector<std::size_t> pick(sets.size());
    for (std::size_t s = sets.size(); s-- > 0;) {
      pick[s] = rest % values[s].size();
      rest /= values[s].size();
    }
    std::string described;
    for (std::size_t s = 0; s < sets.size(); ++s) {
      const Json& v = values[s][pick[s]];
      j[pointers[s]] = v;
      variant.values[sets[s].pointer] = v;
      variant.name += "_" + pointers[s].back() + "-" + value_text(sets[s].values[pick[s]]);
      described += (described.empty() ? "" : ", ") + sets[s].pointer + "=" + sets[s].values[pick[s]];
    }
    variant.name = sanitize_id(variant.name);
    scene::make_asset_paths_absolute(j, base_dir);
    variant.text = j.dump(2) + "\n";
    try {
      (void)scene::load_scene_text(variant.text, "variant", base_dir);
    } catch (const InputError& e) {
      const std::string why = without_location(e.what());
      for (std::size_t s = 0; s < sets.size(); ++s) {
        const std::string unknown = sets[s].pointer + ": unknown key";
        if (why.rfind(unknown, 0) != 0) continue;
        const auto mean = why.find("did you mean '");
        throw InputError(
            "wedge: " + sets[s].pointer + ": no such key in " + scene_path +
            (mean == std::string::npos ? " (" + why.substr(unknown.size() + 2) + ")" : " (" + why.substr(mean) + ")"));
      }
      throw InputError("wedge: variant " + variant.name + " (" + described + "): " + why);
    }
    wedge.variants.push_back(std::move(variant));
  }
  return wedge;
}

std::string wedge_manifest_path(const std::string& dir) { return dir + "/wedge.json"; }

void write_wedge(const Wedge& wedge, const std::string& dir) {
  cache::ensure_directory(dir);
  std::error_code ignored;
  fs::remove(wedge_manifest_path(dir), ignored);
  Json sets = Json::array();
  for (const WedgeSet& s : wedge.sets) sets.push_back({{"pointer", s.pointer}, {"values", s.values}});
  Json variants = Json::array();
  for (const WedgeVariant& v : wedge.variants) {
    write_file_atomically(dir + "/" + v.name + ".json", v.text);
    variants.push_back({{"name", v.name}, {"scene", v.name + ".json"}, {"values", v.values}});
  }
  const Json manifest = {
      {"kind", "wedge"}, {"format", 1}, {"scene", wedge.scene}, {"sets", sets}, {"variants", variants}};
  write_file_atomically(wedge_manifest_path(dir), manifest.dump(2) + "\n");
}

Wedge make_wedge(const std::string& scene_path, const std::vector<std::string>& sets, const std::string& dir) {
  std::vector<WedgeSet> parsed;
  for (const std::string& s : sets) parsed.push_back(parse_wedge_set(s));
  Wedge wedge = expand_wedge(scene_path, scene::read_text_file(scene_path, "scene"), parsed);
  write_wedge(wedge, dir);
  return wedge;
}

WedgeManifest read_wedge_manifest(const std::string& path, const nlohmann::json& j) {
  try {
    WedgeManifest m;
    m.scene = j.at("scene").get<std::string>();
    for (const auto& s : j.at("sets")) m.pointers.push_back(s.at("pointer").get<std::string>());
    const fs::path dir = fs::absolute(path).parent_path();
    for (const auto& v : j.at("variants")) {
      const fs::path scene = v.at("scene").get<std::string>();
      m.variants.push_back({v.at("name").get<std::string>(),
                            (scene.is_absolute() ? scene : dir / scene).lexically_normal().string(), v.at("values")});
    }
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a wedge manifest (" + std::string(e.what()) + ")");
  }
}

}  // namespace weft::farm

#include "weft/farm/suite.hpp"

#include <filesystem>

#include "weft/core/document.hpp"
#include "weft/core/error.hpp"
#include "weft/core/json_reader.hpp"
#include "weft/farm/job.hpp"
#include "weft/scene/read_text_file.hpp"

namespace weft::farm {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& base_dir, const std::string& path) {
  const fs::path p(path);
  return (p.is_absolute() ? p : fs::absolute(base_dir) / p).lexically_normal().string();
}

}  // namespace

Suite parse_suite(const std::string& text, const std::string& path, const std::string& base_dir) {
  const Document doc(text, path, base_dir);
  ObjectReader root(doc, doc.root(), "", {"tol_abs", "tol_rel", "scenes"});
  const double tol_abs = root.number_or("tol_abs", 0.0, Range::at_least(0.0));
  const double tol_rel = root.number_or("tol_rel", 0.0, Range::at_least(0.0));
  const nlohmann::json& scenes = read_array(doc, root.require("scenes"), "/scenes", "suite scenes");
  if (scenes.empty()) doc.fail("/scenes", "expected at least one scene");
  Suite suite;
  suite.path = path;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const std::string pointer = "/scenes/" + std::to_string(k);
    ObjectReader r(doc, scenes[k], pointer, {"name", "scene", "golden", "tol_abs", "tol_rel", "frames"});
    SuiteEntry e;
    e.pointer = pointer;
    const std::string written = r.string("scene");
    e.scene = resolve(base_dir, written);
    e.golden = resolve(base_dir, r.string("golden"));
    e.name = r.string_or("name", fs::path(written).stem().string());
    if (sanitize_id(e.name) != e.name || e.name == kCollectId)
      doc.fail(r.pointer_of("name"),
               "expected a name of letters, digits, '.', '_' and '-' (not 'collect'), got '" + e.name + "'");
    for (const SuiteEntry& other : suite.entries)
      if (other.name == e.name)
        doc.fail(
            r.has("name") ? r.pointer_of("name") : r.pointer_of("scene"),
            "the name '" + e.name + "' is already used by " + other.pointer + "; give each scene its own \"name\"");
    e.tol_abs = r.number_or("tol_abs", tol_abs, Range::at_least(0.0));
    e.tol_rel = r.number_or("tol_rel", tol_rel, Range::at_least(0.0));
    if (const nlohmann::json* frames = r.find("frames")) {
      const std::vector<int> f = read_integers(doc, *frames, r.pointer_of("frames"), 2, Range::at_least(0.0));
      if (f[0] > f[1]) doc.fail(r.pointer_of("frames"), "expected [first, last] with first <= last");
      e.frames = cache::FrameRange{f[0], f[1]};
    }
    r.finish();
    suite.entries.push_back(e);
  }
  root.finish();
  return suite;
}

Suite read_suite(const std::string& path) {
  const std::string text = scene::read_text_file(path, "suite");
  std::string base_dir = fs::path(path).parent_path().string();
  if (base_dir.empty()) base_dir = ".";
  return parse_suite(text, path, base_dir);
}

void check_golden_caches(const Suite& suite) {
  for (const SuiteEntry& e : suite.entries) {
    std::error_code ec;
    if (!fs::is_regular_file(e.golden, ec))
      throw IoError(suite.path + ": " + e.pointer + " (" + e.name + "): golden cache '" + e.golden +
                    "' does not exist");
  }
}

}  // namespace weft::farm

#include "weft/scene/locate.hpp"

#include "weft/core/source_map.hpp"

namespace weft::scene {

std::string message_at(const Scene& scene, const std::string& pointer, const std::string& message) {
  const SourceMap map(scene.text);
  // A key at its default is not in the text: locate its object, the deepest enclosing value written.
  std::string at = pointer;
  while (!at.empty() && map.raw(at).empty()) at = at.substr(0, at.rfind('/'));
  const TextLocation where = map.value_location(at);
  return scene.path + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) + ": " + pointer + ": " +
         message;
}

}  // namespace weft::scene

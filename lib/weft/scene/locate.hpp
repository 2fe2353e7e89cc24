#pragma once
// Located messages about a loaded scene, for checks that need more than the reader knows (e.g. the stable step).
#include <string>

#include "weft/scene/scene.hpp"

namespace weft::scene {

/// "path:line:column: pointer: message", located at the value at `pointer` in the scene's text (at its nearest
/// enclosing value when `pointer` is not written, e.g. a key left at its default).
std::string message_at(const Scene& scene, const std::string& pointer, const std::string& message);

}  // namespace weft::scene

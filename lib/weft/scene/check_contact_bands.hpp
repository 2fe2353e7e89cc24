#pragma once
// A check of a resolved scene that needs two of its parts at once: each obstacle's contact band against every cloth.
#include "weft/scene/scene.hpp"

namespace weft::scene {

/// InputError at the obstacle's /tau when an obstacle's contact band is not wider than the thickness of a cloth.
void check_contact_bands(const Scene& scene);

}  // namespace weft::scene

#include "weft/scene/check_contact_bands.hpp"

#include <string>

#include "weft/core/error.hpp"

namespace weft::scene {

void check_contact_bands(const Scene& scene) {
  for (const Obstacle& o : scene.obstacles) {
    if (!o.tau) continue;
    for (const Cloth& cloth : scene.cloths)
      if (!(*o.tau > cloth.material.thickness))
        throw InputError(o.pointer + "/tau: expected a band wider than the thickness of cloth '" + cloth.name + "' (" +
                         std::to_string(cloth.material.thickness) + " m), got " + std::to_string(*o.tau));
  }
}

}  // namespace weft::scene

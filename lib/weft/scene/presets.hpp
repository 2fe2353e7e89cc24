#pragma once
// Named cloth materials built from published measurements (../shared/materials/measured-fabrics.csv, copied
// into presets.cpp; tests/scene/presets_test.cpp checks the copy). scenes/README.md tabulates them with sources.
#include <optional>
#include <string>
#include <vector>

#include "weft/scene/scene.hpp"

namespace weft::scene {

/// Damping time used when a material gives none, s. Not measured: a numerical choice, with or without a preset.
inline constexpr double kDefaultDamping = 1e-3;
/// Coulomb friction used when a material gives none. Not measured: a typical cloth-on-solid value.
inline constexpr double kDefaultFriction = 0.3;

/// Names of the material presets, in the order scenes/README.md lists them.
const std::vector<std::string>& preset_names();
/// The preset `name` (with `preset` set to it and the default damping and friction); nullopt if there is none.
std::optional<Material> find_preset(const std::string& name);

}  // namespace weft::scene

// The contact band of an obstacle must be wider than every cloth's thickness, or contact cannot hold a cloth
// outside it: the check names the obstacle's /tau and the cloth.
#include "weft/scene/check_contact_bands.hpp"

#include <gtest/gtest.h>

#include <string>

#include "weft/core/error.hpp"
#include "weft/scene/load.hpp"

namespace weft::scene {
namespace {

Scene with_band(const std::string& tau) {
  return load_scene_text(R"({
    "frames": {"end": 2},
    "cloths": [{"name": "thin", "mesh": {"grid": {"size": [1, 1], "resolution": [4, 4]}},
                "material": {"preset": "cotton", "thickness": 0.001}},
               {"name": "thick", "mesh": {"grid": {"size": [1, 1], "resolution": [4, 4]}},
                "material": {"preset": "cotton", "thickness": 0.004}}],
    "obstacles": [{"name": "floor", "shape": {"plane": {}}},
                  {"name": "ball", "shape": {"sphere": {"radius": 0.2}}, "tau": )" +
                             tau + "}]}",
                         "bands.json", ".");
}

TEST(CheckContactBands, ABandNarrowerThanAClothIsAnErrorAtItsTau) {
  try {
    check_contact_bands(with_band("0.003"));  // wider than "thin", not than "thick"
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/obstacles/1/tau: expected a band wider than the thickness of cloth 'thick' (0.004000 m), got "
              "0.003000");
  }
}

TEST(CheckContactBands, BandsWiderThanEveryClothAndUnsetOnesPass) {
  EXPECT_NO_THROW(check_contact_bands(with_band("0.005")));
}

}  // namespace
}  // namespace weft::scene

// Wedge expansion: the cartesian product, variant names and manifest, typed values, and the errors of a bad pointer
// or value, with no manifest left behind.
#include "weft/farm/wedge.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/error.hpp"
#include "weft/scene/load.hpp"

namespace {

namespace fs = std::filesystem;
using weft::farm::expand_wedge;
using weft::farm::parse_wedge_set;

const std::string kScene = R"({"frames": {"end": 6},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [8, 8]}},
              "material": {"preset": "cotton", "bending_stiffness": 1e-6}}],
  "solver": {"self_collision": false}})";

// The message of the InputError that `f` throws, or "" when it throws none.
template <class F>
std::string input_error(F f) {
  try {
    f();
  } catch (const weft::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Wedge, IsTheCartesianProductWithTheLastSetFastest) {
  const auto w = expand_wedge(
      "x.json", kScene,
      {parse_wedge_set("/cloths/0/material/bending_stiffness=1e-6,1e-5,1e-4"), parse_wedge_set("/frames/end=4, 6")});
  ASSERT_EQ(w.variants.size(), 6u);
  EXPECT_EQ(w.variants[0].name, "v0_bending_stiffness-1e-6_end-4");
  EXPECT_EQ(w.variants[1].name, "v1_bending_stiffness-1e-6_end-6");
  EXPECT_EQ(w.variants[5].name, "v5_bending_stiffness-1e-4_end-6");
  const auto j = nlohmann::json::parse(w.variants[3].text);
  // Exactly the value typed: 1e-5 parses to the same double.
  EXPECT_EQ(j["cloths"][0]["material"]["bending_stiffness"].get<double>(), 1e-5);
  EXPECT_EQ(j["frames"]["end"].get<int>(), 6);
  EXPECT_EQ(w.variants[3].values["/frames/end"].get<int>(), 6);
  // Every variant is a valid scene.
  for (const auto& v : w.variants) EXPECT_NO_THROW(weft::scene::load_scene_text(v.text, v.name, "."));
}

TEST(Wedge, ANewKeyOfAnExistingObjectIsCheckedByTheSceneReader) {
  // `density` is not written (the preset gives it), but the material takes it.
  const auto w = expand_wedge("x.json", kScene, {parse_wedge_set("/cloths/0/material/density=0.1,0.2")});
  ASSERT_EQ(w.variants.size(), 2u);
  EXPECT_EQ(nlohmann::json::parse(w.variants[1].text)["cloths"][0]["material"]["density"].get<double>(), 0.2);
}

TEST(Wedge, BadPointersAndValuesNameWhatIsWrong) {
  const auto expand = [](const std::string& set) {
    return input_error([&] { expand_wedge("scenes/x.json", kScene, {parse_wedge_set(set)}); });
  };
  EXPECT_EQ(expand("/cloths/0/material/bending_stifness=1e-6"),
            "wedge: /cloths/0/material/bending_stifness: no such key in scenes/x.json (did you mean "
            "'bending_stiffness'?)");
  EXPECT_EQ(expand("/cloths/0/materal/density=1"),
            "wedge: /cloths/0/materal: no such key in scenes/x.json (did you mean 'material'?)");
  EXPECT_EQ(expand("/cloths/2/material/density=1"),
            "wedge: /cloths/2: no such element in scenes/x.json (the array has 1 element)");
  EXPECT_EQ(expand("/cloths/0/material/bending_stiffness=1e-6,soft"),
            "wedge: /cloths/0/material/bending_stiffness: expected a number (as the scene has 1e-06), got 'soft'");
  EXPECT_EQ(expand("/solver/self_collision=yes"),
            "wedge: /solver/self_collision: expected true or false (as the scene has false), got 'yes'");
  EXPECT_EQ(expand("/cloths/0/mesh/grid/size=2"),
            "wedge: /cloths/0/mesh/grid/size: the scene has an array here; set its elements or members one by one, "
            "e.g. /cloths/0/mesh/grid/size/0=...");
  EXPECT_EQ(expand("/cloths/0/material/density=-1"),
            "wedge: variant v0_density--1 (/cloths/0/material/density=-1): /cloths/0/material/density: expected a "
            "number > 0, got -1");
  EXPECT_EQ(input_error([] { parse_wedge_set("cloths=1"); }),
            "wedge: --set 'cloths=1': the pointer must start with '/'; expected POINTER=V1,V2,... such as "
            "/cloths/0/material/bending_stiffness=1e-6,1e-5");
  EXPECT_EQ(input_error([] { parse_wedge_set("/frames/end=4,,6"); }),
            "wedge: --set '/frames/end=4,,6': an empty value; expected POINTER=V1,V2,... such as "
            "/cloths/0/material/bending_stiffness=1e-6,1e-5");
}

TEST(Wedge, TheManifestListsEveryVariantAndIsWrittenLast) {
  const fs::path dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  const auto w = expand_wedge((dir / "x.json").string(), kScene, {parse_wedge_set("/frames/end=4,6")});
  weft::farm::write_wedge(w, (dir / "w").string());
  std::ifstream f(dir / "w" / "wedge.json");
  const auto manifest = nlohmann::json::parse(f);
  EXPECT_EQ(manifest["kind"], "wedge");
  ASSERT_EQ(manifest["variants"].size(), 2u);
  EXPECT_EQ(manifest["variants"][1]["name"], "v1_end-6");
  EXPECT_EQ(manifest["variants"][1]["values"]["/frames/end"], 6);
  EXPECT_TRUE(fs::exists(dir / "w" / "v1_end-6.json"));
  const auto read = weft::farm::read_wedge_manifest((dir / "w" / "wedge.json").string(), manifest);
  EXPECT_EQ(read.variants[0].scene, (dir / "w" / "v0_end-4.json").string());
  EXPECT_EQ(read.pointers, std::vector<std::string>{"/frames/end"});
}

}  // namespace

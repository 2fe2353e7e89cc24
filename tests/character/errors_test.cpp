#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "gltf_bar.hpp"
#include "test_util.hpp"
#include "weft/character/skinned_mesh.hpp"
#include "weft/core/error.hpp"

namespace weft::character {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string path = test::fresh_temp_dir() + "/" + name;
  test::write_file(path, text);
  return path;
}

AnimationChoice named(const std::string& name) {
  AnimationChoice choice;
  choice.name = name;
  return choice;
}

AnimationChoice numbered(int index) {
  AnimationChoice choice;
  choice.index = index;
  return choice;
}

std::string input_error_of(const std::string& path, const AnimationChoice& choice) {
  try {
    SkinnedMesh::load(path, choice);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(CharacterErrors, MissingFileOrFolderIsAnIoError) {
  const std::string dir = test::fresh_temp_dir();
  EXPECT_THROW(SkinnedMesh::load(dir + "/missing.gltf", {}), IoError);
  EXPECT_THROW(SkinnedMesh::load(dir, {}), IoError);
}

TEST(CharacterErrors, UnreadableContentIsAnIoError) {
  EXPECT_THROW(SkinnedMesh::load(write("junk.gltf", "not a glTF file"), {}), IoError);
}

TEST(CharacterErrors, UnknownAnimationNameListsTheAvailableOnes) {
  const std::string path = write("bar.gltf", test::bar_gltf());
  EXPECT_EQ(input_error_of(path, named("Walk")), "animation 'Walk' not found; the file has: 'Bend', 'Rise'");
}

TEST(CharacterErrors, AnimationIndexOutOfRange) {
  const std::string path = write("bar.gltf", test::bar_gltf());
  const std::string expected = " is out of range; the file has 2 animations: 'Bend', 'Rise'";
  EXPECT_EQ(input_error_of(path, numbered(2)), "animation index 2" + expected);
  EXPECT_EQ(input_error_of(path, numbered(-1)), "animation index -1" + expected);
  EXPECT_NO_THROW(SkinnedMesh::load(path, numbered(1)));  // the guard lets the last index through
}

TEST(CharacterErrors, FileWithoutAnimationsSaysSo) {
  // A static shape is the plain mesh obstacle's job, not this stage's.
  const std::string cube =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
      "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  EXPECT_EQ(input_error_of(write("cube.obj", cube), {}), "the file has no animations (a static shape is a plain mesh)");
  test::BarOptions still;
  still.animated = false;
  EXPECT_EQ(input_error_of(write("still.gltf", test::bar_gltf(still)), {}),
            "the file has no animations (a static shape is a plain mesh)");
}

TEST(CharacterErrors, NonFiniteCoordinate) {
  test::BarOptions options;
  options.nan_vertex = true;
  EXPECT_EQ(input_error_of(write("nan.gltf", test::bar_gltf(options)), named("Bend")),
            "mesh 'bar-0': vertex 0 has a non-finite coordinate");  // assimp names primitive 0 of mesh 'bar' so
}

TEST(CharacterErrors, NonFiniteTimeMapping) {
  const std::string path = write("bar.gltf", test::bar_gltf());
  AnimationChoice choice = named("Bend");
  choice.speed = std::numeric_limits<double>::infinity();
  EXPECT_EQ(input_error_of(path, choice), "animation offset and speed must be finite");
}

TEST(CharacterErrors, FileWithoutTrianglesSaysSo) {
  // glTF allows a skinned line strip; with nothing but lines there is no surface to collide with.
  std::string lines = test::bar_gltf();
  const std::string indices = "\"indices\": ", mode = "\"mode\": 1, ";
  for (std::size_t at = lines.find(indices); at != std::string::npos; at = lines.find(indices, at + mode.size() + 1)) {
    lines.insert(at, mode);
  }
  EXPECT_EQ(input_error_of(write("lines.gltf", lines), named("Bend")),
            "the file has no triangles, only points or lines");
}

}  // namespace
}  // namespace weft::character

#include "weft/scene/mesh_import.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "test_util.hpp"
#include "weft/core/error.hpp"

namespace weft::scene {
namespace {

// /usr/share/assimp/models/OBJ/box.obj: a unit cube as 8 vertices and 6 quads.
constexpr const char* kBoxObj = R"(o 1
v -0.5 -0.5 0.5
v -0.5 -0.5 -0.5
v -0.5 0.5 -0.5
v -0.5 0.5 0.5
v 0.5 -0.5 0.5
v 0.5 -0.5 -0.5
v 0.5 0.5 -0.5
v 0.5 0.5 0.5
f 4 3 2 1
f 2 6 5 1
f 3 7 6 2
f 8 7 3 4
f 5 8 4 1
f 6 7 8 5
)";

std::string write_obj(const std::string& name, const std::string& text) {
  const std::string path = test::fresh_temp_dir() + "/" + name;
  test::write_file(path, text);
  return path;
}

std::string input_error_of(const std::string& path) {
  try {
    import_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(MeshImport, BoxQuadsBecomeTwelveTrianglesOnEightVertices) {
  const TriangleMesh mesh = import_mesh(write_obj("box.obj", kBoxObj));
  EXPECT_EQ(mesh.positions.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
  std::set<std::array<double, 3>> corners;
  for (const Vec3& x : mesh.positions) {
    EXPECT_EQ(x.cwiseAbs(), Vec3::Constant(0.5));  // read exactly from the file
    corners.insert({x.x(), x.y(), x.z()});
  }
  EXPECT_EQ(corners.size(), 8u);
  // A closed surface: every edge is shared by exactly two triangles, in opposite directions.
  std::set<std::pair<int, int>> directed;
  for (const Tri& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(directed.insert({t[k], t[(k + 1) % 3]}).second);
  }
  for (const auto& [a, b] : directed) EXPECT_TRUE(directed.count({b, a})) << a << "-" << b;
}

TEST(MeshImport, SystemBoxModelImportsLikeItsCopy) {
  const std::string path = "/usr/share/assimp/models/OBJ/box.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  const TriangleMesh mesh = import_mesh(path);
  EXPECT_EQ(mesh.positions.size(), 8u);
  EXPECT_EQ(mesh.triangles.size(), 12u);
}

TEST(MeshImport, WeldsVerticesSharedAcrossObjectsAndNormals) {
  // Two quads in separate objects with their own copies of the shared edge x = 1, and different normals, so
  // that assimp keeps the copies apart: welding by position joins them into one 2 x 1 strip.
  const std::string obj = R"(v 0 0 0
v 1 0 0
v 1 0 1
v 0 0 1
v 1 0 0
v 2 0 0
v 2 0 1
v 1 0 1
vn 0 1 0
vn 0 0.6 0.8
o left
f 1//1 4//1 3//1 2//1
o right
f 5//2 8//2 7//2 6//2
)";
  const TriangleMesh mesh = import_mesh(write_obj("strip.obj", obj));
  EXPECT_EQ(mesh.positions.size(), 6u);
  EXPECT_EQ(mesh.triangles.size(), 4u);
  // Connected: some triangle of each half uses a vertex on x = 1 that the other half uses too.
  std::set<int> left, right;
  for (const Tri& t : mesh.triangles) {
    double cx = 0;
    for (int v : t) cx += mesh.positions[v].x() / 3;
    for (int v : t) (cx < 1 ? left : right).insert(v);
  }
  std::set<int> shared;
  for (int v : left) {
    if (right.count(v)) shared.insert(v);
  }
  EXPECT_EQ(shared.size(), 2u);
}

TEST(MeshImport, KeepsTheFilesVertexOrder) {
  // The faces use the vertices last to first: assimp numbers them by first use (3, 2, 0, 1), the file does not.
  const TriangleMesh mesh =
      import_mesh(write_obj("order.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 4 3 1\nf 3 2 1\n"));
  ASSERT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.positions[0], Vec3(0, 0, 0));
  EXPECT_EQ(mesh.positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(mesh.positions[2], Vec3(1, 0, 1));
  EXPECT_EQ(mesh.positions[3], Vec3(0, 0, 1));
  EXPECT_EQ(mesh.triangles, (Tris{{3, 2, 0}, {2, 1, 0}}));
}

TEST(MeshImport, KeepsTheOrderOfCoordinatesWithManyDigits) {
  // assimp's own float parsing may differ from the correctly rounded float by an ulp: every vertex still matches.
  std::string text;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "v %.12f %.12f %.12f\n", 0.1234567891 * i + 1e-7, 0.7 - 0.0123456789013 * i,
                  1.0 + 0.3333333333337 * (i % 2));
    text += line;
  }
  // A strip: triangles (i, i+1, i+2), written from the last to the first.
  for (int i = n - 3; i >= 0; --i)
    text += "f " + std::to_string(i + 1) + " " + std::to_string(i + 2) + " " + std::to_string(i + 3) + "\n";
  const TriangleMesh mesh = import_mesh(write_obj("digits.obj", text));
  ASSERT_EQ(mesh.positions.size(), std::size_t(n));
  for (int i = 0; i < n; ++i) {
    // assimp reads floats: about 1e-7 relative.
    EXPECT_TRUE(test::is_near(mesh.positions[i],
                              Vec3(0.1234567891 * i + 1e-7, 0.7 - 0.0123456789013 * i, 1.0 + 0.3333333333337 * (i % 2)),
                              0.0, 1e-6))
        << "vertex " << i;
  }
  EXPECT_EQ(mesh.triangles.front(), (Tri{n - 3, n - 2, n - 1}));
}

TEST(MeshImport, UnusedObjVertexIsAnInputError) {
  // assimp drops a vertex no face uses; the README says it is an error.
  EXPECT_EQ(input_error_of(write_obj("unused.obj", "v 0 0 0\nv 1 0 0\n# comment\nv 5 5 5\nv 0 0 1\nf 1 4 2\n")),
            "vertex 2 (line 4) at (5, 5, 5) is not used by any triangle");
}

TEST(MeshImport, RepeatedVertexIsDegenerate) {
  EXPECT_EQ(input_error_of(write_obj("rep.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\nf 1 2 2\n")),
            "triangle 1 (vertices 0, 1, 1) is degenerate: it repeats a vertex");  // the file's numbering
}

TEST(MeshImport, CollinearTriangleIsDegenerate) {
  const std::string message =
      input_error_of(write_obj("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 0 1\nf 1 4 2\nf 1 2 3\n"));
  // Bounding box diagonal^2 = 2^2 + 1^2 = 5 m^2.
  EXPECT_EQ(message,
            "triangle 1 (vertices 0, 1, 2) is degenerate: area 0 m^2 is below 1e-12 * bounding-box "
            "diagonal^2 = 5e-12 m^2");
}

TEST(MeshImport, TinyButRealTriangleIsKept) {
  // Area 0.5e-6 * 1 m^2 over a bbox diagonal^2 of ~2: far above 1e-12 relative.
  const TriangleMesh mesh = import_mesh(write_obj("thin.obj", "v 0 0 0\nv 1 0 0\nv 0 0 0.000001\nf 1 3 2\n"));
  EXPECT_EQ(mesh.triangles.size(), 1u);
}

TEST(MeshImport, NonFiniteCoordinateIsAnInputError) {
  const std::string message = input_error_of(write_obj("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\n"));
  EXPECT_EQ(message.rfind("a vertex has a non-finite coordinate (", 0), 0u) << message;
}

TEST(MeshImport, LinesAreNotCloth) {
  EXPECT_EQ(input_error_of(write_obj("line.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\nl 1 2\n")),
            "face 1 has 2 vertices (points and lines are not cloth)");
}

TEST(MeshImport, OnlyLinesMeansNoTriangles) {
  EXPECT_EQ(input_error_of(write_obj("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n")),
            "face 0 has 2 vertices (points and lines are not cloth)");
}

TEST(MeshImport, MissingUnreadableAndUnknownFilesAreIoErrors) {
  const std::string dir = test::fresh_temp_dir();
  EXPECT_THROW(import_mesh(dir + "/absent.obj"), IoError);
  EXPECT_THROW(import_mesh(dir), IoError);  // a directory
  test::write_file(dir + "/garbage.xyz", "hello\n");
  EXPECT_THROW(import_mesh(dir + "/garbage.xyz"), IoError);
}

}  // namespace
}  // namespace weft::scene

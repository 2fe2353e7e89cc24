#include "weft/scene/mesh_import.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "weft/core/error.hpp"
#include "weft/core/input_file.hpp"

namespace weft::scene {

namespace {

// Relative to the squared bounding-box diagonal, so that the test does not depend on the file's units.
constexpr double kDegenerateAreaFactor = 1e-12;

std::string format_position(const Vec3& p) {
  std::ostringstream s;
  s.precision(17);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

void check_readable(const std::string& path) {
  // stat() before open(): a FIFO would block open(), and a device has no end.
  const std::string problem = input_file_problem(path, "mesh", kMaxAssetFileBytes);
  if (!problem.empty()) throw IoError(problem);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError(std::strerror(errno));
}

}  // namespace

TriangleMesh import_mesh(const std::string& path) {
  check_readable(path);
  Assimp::Importer importer;
  // No aiProcess_FindDegenerates or aiProcess_FindInvalidData: they would drop or fix data silently.
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) throw IoError(importer.GetErrorString());

  // Merge all meshes, then weld: assimp joins vertices only when all their attributes (normals, uvs) agree,
  // and separate meshes never share vertices, but the cloth must be connected wherever positions coincide.
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> index_of_position;
  std::set<std::pair<int, std::array<double, 2>>> uv_of_vertex;  // a welded vertex keeps every UV it had
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    std::vector<int> welded(part->mNumVertices);
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      const Vec3 x(p.x, p.y, p.z);
      if (!x.allFinite()) throw InputError("a vertex has a non-finite coordinate " + format_position(x));
      const auto inserted = index_of_position.emplace(std::array<double, 3>{x.x(), x.y(), x.z()},
                                                      static_cast<int>(mesh.positions.size()));
      if (inserted.second) mesh.positions.push_back(x);
      welded[v] = inserted.first->second;
      if (part->HasTextureCoords(0)) {
        const aiVector3D& uv = part->mTextureCoords[0][v];
        uv_of_vertex.emplace(welded[v], std::array<double, 2>{uv.x, uv.y});
      }
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) {
        throw InputError("face " + std::to_string(mesh.triangles.size()) + " has " + std::to_string(face.mNumIndices) +
                         (face.mNumIndices == 1 ? " vertex" : " vertices") + " (points and lines are not cloth)");
      }
      Tri t;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= part->mNumVertices) throw IoError("assimp returned a face with an invalid index");
        t[k] = welded[face.mIndices[k]];
      }
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty()) throw InputError("the file contains no triangles");
  for (const auto& [v, uv] : uv_of_vertex) mesh.uvs.emplace_back(v, Vec2(uv[0], uv[1]));

  std::vector<bool> is_used(mesh.positions.size(), false);
  for (const Tri& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) is_used[t[k]] = true;
  }
  for (std::size_t v = 0; v < is_used.size(); ++v) {
    if (!is_used[v]) {
      throw InputError("vertex " + std::to_string(v) + " at " + format_position(mesh.positions[v]) +
                       " is not used by any triangle");
    }
  }

  Vec3 lo = mesh.positions.front(), hi = lo;
  for (const Vec3& x : mesh.positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double min_area = kDegenerateAreaFactor * (hi - lo).squaredNorm();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Tri& t = mesh.triangles[f];
    const std::string name = "triangle " + std::to_string(f) + " (vertices " + std::to_string(t[0]) + ", " +
                             std::to_string(t[1]) + ", " + std::to_string(t[2]) + ")";
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      throw InputError(name + " is degenerate: it repeats a vertex");
    }
    const Vec3& a = mesh.positions[t[0]];
    const double area = 0.5 * (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a).norm();
    if (area < min_area) {
      std::ostringstream s;
      s << name << " is degenerate: area " << area << " m^2 is below 1e-12 * bounding-box diagonal^2 = " << min_area
        << " m^2";
      throw InputError(s.str());
    }
  }
  return mesh;
}

}  // namespace weft::scene

#include "weft/scene/mesh_import.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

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

// Whether `path` ends in ".obj", in any case.
bool is_obj(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj";
}

// The positions of an OBJ file's "v" lines in file order, each with its line number.
struct FileVertex {
  Vec3 x;
  long long line = 0;
};
std::vector<FileVertex> obj_vertices(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError(std::strerror(errno));
  std::vector<FileVertex> out;
  std::string line;
  long long number = 0;
  while (std::getline(file, line)) {
    ++number;
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || (line.compare(start, 2, "v ") != 0 && line.compare(start, 2, "v\t") != 0))
      continue;
    const char* p = line.c_str() + start + 2;
    Vec3 x;
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      x[k] = std::strtod(p, &end);
      if (end == p) throw InputError("line " + std::to_string(number) + ": a vertex needs 3 coordinates");
      p = end;
    }
    out.push_back({x, number});
  }
  if (file.bad()) throw IoError(std::strerror(errno));
  return out;
}

using PositionKey = std::array<float, 3>;
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    std::size_t h = 0;
    for (float f : k) h = h * 1000003u ^ std::hash<float>()(f);
    return h;
  }
};

// The imported vertex at `x` (read from the file in double): assimp reads OBJ coordinates into floats with its own
// fast_atof, which can differ from the correctly rounded float by an ulp or two, so the floats within kUlps of it
// on each axis are tried, the nearest first. -1 when none is.
int find_imported(const std::unordered_map<PositionKey, int, PositionHash>& imported, const Vec3& x) {
  constexpr int kUlps = 3;
  const PositionKey rounded{static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())};
  if (const auto exact = imported.find(rounded); exact != imported.end()) return exact->second;
  std::array<std::vector<float>, 3> near;
  for (int k = 0; k < 3; ++k) {
    float below = rounded[k], above = rounded[k];
    near[k].push_back(rounded[k]);
    for (int u = 0; u < kUlps; ++u) {
      below = std::nextafter(below, -std::numeric_limits<float>::infinity());
      above = std::nextafter(above, std::numeric_limits<float>::infinity());
      near[k].push_back(below);
      near[k].push_back(above);
    }
  }
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (float a : near[0])
    for (float b : near[1])
      for (float c : near[2]) {
        const auto found = imported.find({a, b, c});
        if (found == imported.end()) continue;
        const double d = (Vec3(a, b, c) - x).squaredNorm();
        if (d < best_distance) {
          best_distance = d;
          best = found->second;
        }
      }
  return best;
}

// Renumbers `mesh` (welded in assimp's order, which follows the faces) in the order of the file's "v" lines: a
// welded vertex takes the place of the first line at its position. A line whose position no triangle uses is the
// unused vertex the README forbids (assimp drops it).
void keep_obj_order(const std::string& path, TriangleMesh& mesh) {
  std::unordered_map<PositionKey, int, PositionHash> imported;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3& x = mesh.positions[v];
    imported.emplace(PositionKey{static_cast<float>(x.x()), static_cast<float>(x.y()), static_cast<float>(x.z())},
                     static_cast<int>(v));
  }
  const std::vector<FileVertex> file = obj_vertices(path);
  std::vector<int> new_index(mesh.positions.size(), -1);
  int next = 0;
  std::optional<std::size_t> unused;
  for (std::size_t i = 0; i < file.size(); ++i) {
    const int v = find_imported(imported, file[i].x);
    if (v < 0) {
      if (!unused) unused = i;
    } else if (new_index[v] < 0) {
      new_index[v] = next++;
    }
  }
  // Every imported vertex comes from a "v" line; if one did not match, this reading of the file is not assimp's.
  if (next != static_cast<int>(mesh.positions.size())) {
    throw IoError("cannot match the " + std::to_string(mesh.positions.size()) + " imported vertices to the file's " +
                  std::to_string(file.size()) + " 'v' lines (only " + std::to_string(next) + " match)");
  }
  if (unused) {
    throw InputError("vertex " + std::to_string(*unused) + " (line " + std::to_string(file[*unused].line) + ") at " +
                     format_position(file[*unused].x) + " is not used by any triangle");
  }
  Vec3s positions(mesh.positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v) positions[new_index[v]] = mesh.positions[v];
  mesh.positions = std::move(positions);
  for (Tri& t : mesh.triangles)
    for (int& v : t) v = new_index[v];
  for (auto& [v, uv] : mesh.uvs) v = new_index[v];
  std::sort(mesh.uvs.begin(), mesh.uvs.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first < b.first
                              : std::make_pair(a.second.x(), a.second.y()) < std::make_pair(b.second.x(), b.second.y());
  });
}

}  // namespace

TriangleMesh import_mesh(const std::string& path) {
  check_readable(path, "mesh");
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
  // assimp numbers an OBJ's vertices by their first use in a face; pins, selections and outputs use the file's.
  if (is_obj(path)) keep_obj_order(path, mesh);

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

#pragma once
// A reader for the binary little-endian PLY frames of the Scalable-CCD dataset (float64 x, y, z; faces as a uchar
// count and int32 indices), kept in file order so the dataset's vertex and face ids apply.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "weft/core/types.hpp"

namespace weft::collision::test {

struct PlyMesh {
  Vec3s vertices;
  Tris triangles;
};

inline PlyMesh read_binary_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  long vertices = -1, faces = -1;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream s(line);
    std::string word, kind;
    s >> word;
    if (word == "format" && (s >> kind, kind != "binary_little_endian")) throw std::runtime_error(path + ": " + line);
    if (word == "element") {
      long n = 0;
      s >> kind >> n;
      (kind == "vertex" ? vertices : faces) = n;
    }
  }
  if (vertices < 0 || faces < 0) throw std::runtime_error(path + ": no vertex or face element");
  PlyMesh m;
  m.vertices.resize(vertices);
  for (Vec3& v : m.vertices) {
    double xyz[3];
    in.read(reinterpret_cast<char*>(xyz), sizeof xyz);
    v = Vec3(xyz[0], xyz[1], xyz[2]);
  }
  m.triangles.resize(faces);
  for (Tri& t : m.triangles) {
    unsigned char count = 0;
    in.read(reinterpret_cast<char*>(&count), 1);
    if (count != 3) throw std::runtime_error(path + ": a face that is not a triangle");
    std::int32_t idx[3];
    in.read(reinterpret_cast<char*>(idx), sizeof idx);
    t = {idx[0], idx[1], idx[2]};
  }
  if (!in) throw std::runtime_error(path + ": truncated");
  return m;
}

}  // namespace weft::collision::test

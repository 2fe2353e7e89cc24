#include "weft/cache/obj_writer.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>

#include "weft/core/atomic_file.hpp"

namespace weft::cache {

namespace {

// %.9g, but independent of the C locale (printf would write decimal commas under some locales).
void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, 9);
  out.append(buffer, result.ptr);
}

void append_number(std::string& out, int value) {
  char buffer[16];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

}  // namespace

void write_obj(const std::string& path, const Vec3s& positions, const Tris& triangles) {
  std::string content;
  content.reserve(positions.size() * 40 + triangles.size() * 24);
  for (const Vec3& x : positions) {
    content += "v ";
    append_number(content, x.x());
    content += ' ';
    append_number(content, x.y());
    content += ' ';
    append_number(content, x.z());
    content += '\n';
  }
  for (const Tri& t : triangles) {
    content += "f ";
    append_number(content, t[0] + 1);
    content += ' ';
    append_number(content, t[1] + 1);
    content += ' ';
    append_number(content, t[2] + 1);
    content += '\n';
  }
  write_file_atomically(path, content);
}

std::string obj_frame_path(const std::string& dir, const std::string& cloth, int frame) {
  char number[16];
  std::snprintf(number, sizeof(number), "%04d", frame);
  return (std::filesystem::path(dir) / "obj" / (cloth + "." + number + ".obj")).string();
}

}  // namespace weft::cache

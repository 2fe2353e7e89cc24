#include "gltf_bar.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace weft::character::test {

namespace {

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) n |= std::uint32_t(std::uint8_t(bytes[i + 2]));
    out += kDigits[(n >> 18) & 63];
    out += kDigits[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[n & 63] : '=';
  }
  return out;
}

// One buffer; each add() appends a 4-byte aligned buffer view and an accessor over it, returning its index.
class Buffer {
 public:
  template <class T>
  int add(const std::vector<T>& values, int component_type, const char* type, int count, bool is_position = false) {
    while (bytes_.size() % 4 != 0) bytes_ += '\0';
    const std::size_t offset = bytes_.size();
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    const int index = static_cast<int>(accessors_.size());
    views_.push_back("{\"buffer\": 0, \"byteOffset\": " + std::to_string(offset) +
                     ", \"byteLength\": " + std::to_string(values.size() * sizeof(T)) + "}");
    accessors_.push_back("{\"bufferView\": " + std::to_string(index) + ", \"componentType\": " +
                         std::to_string(component_type) + ", \"count\": " + std::to_string(count) + ", \"type\": \"" +
                         type + "\"" + (is_position ? ", \"min\": [0, -0.1, 0], \"max\": [2, 0.1, 0]" : "") + "}");
    return index;
  }
  std::string json() const {
    std::string out = "\"buffers\": [{\"byteLength\": " + std::to_string(bytes_.size()) +
                      ", \"uri\": \"data:application/octet-stream;base64," + base64(bytes_) + "\"}],\n";
    out += "\"bufferViews\": [" + join(views_) + "],\n\"accessors\": [" + join(accessors_) + "]\n";
    return out;
  }

 private:
  static std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i) out += (i > 0 ? ",\n  " : "\n  ") + items[i];
    return out;
  }
  std::string bytes_;
  std::vector<std::string> views_, accessors_;
};

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;

// Attributes and indices of the half bar with columns x0, x0 + 0.5, x0 + 1, as a glTF primitive.
std::string half_bar(Buffer& buffer, float x0, const BarOptions& options, bool first) {
  std::vector<float> positions;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  for (int column = 0; column < 3; ++column) {
    const float x = x0 + 0.5f * column;
    for (const float y : {-0.1f, 0.1f}) {
      positions.insert(positions.end(), {x, y, 0.0f});
      joints.insert(joints.end(), {0, 1, 0, 0});
      const float tip = x < 1.0f ? 0.0f : (x > 1.0f ? 1.0f : 0.5f);
      float scale = (options.unweighted_end && x == 2.0f) ? 0.0f : 1.0f;
      if (options.half_weights && x == 1.5f) scale = 0.5f;
      weights.insert(weights.end(), {scale * (1.0f - tip), scale * tip, 0.0f, 0.0f});
    }
  }
  if (first && options.nan_vertex) positions[0] = std::numeric_limits<float>::quiet_NaN();
  std::vector<std::uint16_t> indices;
  for (std::uint16_t c = 0; c < 4; c += 2)
    indices.insert(indices.end(),
                   {c, std::uint16_t(c + 2), std::uint16_t(c + 3), c, std::uint16_t(c + 3), std::uint16_t(c + 1)});
  if (first && options.extra_triangles) indices.insert(indices.end(), {1, 1, 0, 3, 2, 0});
  const int p = buffer.add(positions, kFloat, "VEC3", 6, true);
  const int j = buffer.add(joints, kUnsignedShort, "VEC4", 6);
  const int w = buffer.add(weights, kFloat, "VEC4", 6);
  const int i = buffer.add(indices, kUnsignedShort, "SCALAR", static_cast<int>(indices.size()));
  return "{\"attributes\": {\"POSITION\": " + std::to_string(p) + ", \"JOINTS_0\": " + std::to_string(j) +
         ", \"WEIGHTS_0\": " + std::to_string(w) + "}, \"indices\": " + std::to_string(i) + "}";
}

}  // namespace

std::string bar_gltf(const BarOptions& options) {
  Buffer buffer;
  const std::string left = half_bar(buffer, 0.0f, options, true);
  const std::string right = half_bar(buffer, 1.0f, options, false);
  // Column-major inverse bind matrices: the root's is the identity, the tip's moves x = 1 to the origin.
  const int inverse_binds = buffer.add(std::vector<float>{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0,  0, 0, 1,  //
                                                          1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1},
                                       kFloat, "MAT4", 2);
  std::string out = "{\n\"asset\": {\"version\": \"2.0\"},\n\"scene\": 0,\n";
  out += options.plates ? "\"scenes\": [{\"nodes\": [0, 1, 4]}],\n" : "\"scenes\": [{\"nodes\": [0, 1]}],\n";
  out += "\"nodes\": [{\"name\": \"bar\", \"mesh\": 0, \"skin\": 0},\n";
  out += options.plates ? "  {\"name\": \"root\", \"children\": [2, 3]},\n"
                        : "  {\"name\": \"root\", \"children\": [2]},\n";
  out += "  {\"name\": \"tip\", \"translation\": [1, 0, 0]}";
  if (options.plates) {
    out +=
        ",\n  {\"name\": \"plate_a\", \"mesh\": 1}, {\"name\": \"plate_b\", \"mesh\": 1, \"translation\": [0, 5, 0]}";
  }
  out += "],\n\"meshes\": [{\"name\": \"bar\", \"primitives\": [" + left + ",\n  " + right + "]}";
  if (options.plates) {
    std::vector<float> corners;
    for (const Vec3& x : plate()) corners.insert(corners.end(), {float(x.x()), float(x.y()), float(x.z())});
    const int p = buffer.add(corners, kFloat, "VEC3", 3);
    const int i = buffer.add(std::vector<std::uint16_t>{0, 1, 2}, kUnsignedShort, "SCALAR", 3);
    out += ",\n  {\"name\": \"plate\", \"primitives\": [{\"attributes\": {\"POSITION\": " + std::to_string(p) +
           "}, \"indices\": " + std::to_string(i) + "}]}";
  }
  out += "],\n";
  out += "\"skins\": [{\"joints\": [1, 2], \"inverseBindMatrices\": " + std::to_string(inverse_binds) + "}],\n";
  if (options.animated) {
    const float s = static_cast<float>(std::sqrt(0.5));
    const int bend_times = buffer.add(std::vector<float>{0, 1}, kFloat, "SCALAR", 2);
    const int bend_turns = buffer.add(std::vector<float>{0, 0, 0, 1, 0, 0, s, s}, kFloat, "VEC4", 2);
    const int rise_times = buffer.add(std::vector<float>{0, 2}, kFloat, "SCALAR", 2);
    const int rise_moves = buffer.add(std::vector<float>{0, 0, 0, 0, 0, 1}, kFloat, "VEC3", 2);
    auto animation = [](const char* name, int input, int output, int node, const char* path) {
      return std::string("{\"name\": \"") + name + "\", \"samplers\": [{\"input\": " + std::to_string(input) +
             ", \"output\": " + std::to_string(output) + ", \"interpolation\": \"LINEAR\"}], " +
             "\"channels\": [{\"sampler\": 0, \"target\": {\"node\": " + std::to_string(node) + ", \"path\": \"" +
             path + "\"}}]}";
    };
    out += "\"animations\": [" + animation("Bend", bend_times, bend_turns, 2, "rotation") + ",\n  " +
           animation("Rise", rise_times, rise_moves, 1, "translation") + "],\n";
  }
  return out + buffer.json() + "}\n";
}

Vec3s plate() { return {Vec3(0, 0, 0.5), Vec3(1, 0, 0.5), Vec3(0, 1, 0.5)}; }

Vec3 bent_bar(double x, double y, double degrees) {
  const double a = degrees * std::acos(-1.0) / 180.0;
  const Vec3 tip(1 + (x - 1) * std::cos(a) - y * std::sin(a), (x - 1) * std::sin(a) + y * std::cos(a), 0);
  if (x < 1) return Vec3(x, y, 0);
  if (x > 1) return tip;
  return 0.5 * Vec3(x, y, 0) + 0.5 * tip;
}

}  // namespace weft::character::test

#include "weft/scene/read_placement.hpp"

#include <algorithm>

#include "weft/core/json_reader.hpp"

namespace weft::scene::detail {

Placement read_transform(const Document& doc, const nlohmann::json* value, const std::string& pointer) {
  Placement placement;
  if (value == nullptr) return placement;
  ObjectReader r(doc, *value, pointer, {"translate", "rotate", "scale"});
  placement.translation = r.vec3_or("translate", Vec3::Zero());
  placement.rotation = euler_degrees_to_quat(r.vec3_or("rotate", Vec3::Zero()));
  placement.scale = r.number_or("scale", 1.0, Range::greater(0.0));
  r.finish();
  return placement;
}

Motion read_motion(const Document& doc, const nlohmann::json& value, const std::string& pointer) {
  read_array(doc, value, pointer, "motion keys");
  // An empty list would read as "moves" but do nothing: ask for the key to be left out instead.
  if (value.empty()) doc.fail_expected(pointer, value, "a non-empty array of motion keys (omit 'motion' if static)");

  struct Indexed {
    MotionKey key;
    std::size_t index;  // position in the file, for messages
  };
  std::vector<Indexed> keys;
  for (std::size_t k = 0; k < value.size(); ++k) {
    ObjectReader r(doc, value[k], append_pointer(pointer, std::to_string(k)), {"time", "translate", "rotate"});
    MotionKey key;
    key.time = r.number("time", Range::at_least(0.0));
    key.translate = r.vec3_or("translate", Vec3::Zero());
    key.rotate = r.vec3_or("rotate", Vec3::Zero());
    r.finish();
    keys.push_back({key, k});
  }
  std::stable_sort(keys.begin(), keys.end(),
                   [](const Indexed& a, const Indexed& b) { return a.key.time < b.key.time; });
  Motion motion;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (k > 0 && keys[k].key.time == keys[k - 1].key.time) {
      // Report the later of the two in the file; stable sorting keeps file order among equal times.
      const auto time_of = [&](std::size_t index) {
        return append_pointer(append_pointer(pointer, std::to_string(index)), "time");
      };
      doc.fail_expected(time_of(keys[k].index), value[keys[k].index]["time"],
                        "a time different from " + time_of(keys[k - 1].index));
    }
    motion.keys.push_back(keys[k].key);
  }
  return motion;
}

}  // namespace weft::scene::detail

#include "weft/core/document.hpp"

#include <algorithm>

#include "weft/core/error.hpp"

namespace weft {

namespace {

// `pointer` with every reference token over kMaxShownToken characters cut short: a 20 MiB key is not echoed.
std::string shown_pointer(const std::string& pointer) {
  constexpr std::size_t kMaxShownToken = 60;
  std::string shown;
  std::size_t begin = 0;
  while (begin < pointer.size()) {
    std::size_t end = pointer.find('/', begin + 1);
    if (end == std::string::npos) end = pointer.size();
    const std::size_t length = end - begin;  // with its '/'
    if (length > kMaxShownToken + 1) {
      shown += pointer.substr(begin, kMaxShownToken - 2) + "... (" + std::to_string(length - 1) + " characters)";
    } else {
      shown += pointer.substr(begin, length);
    }
    begin = end;
  }
  return shown;
}

std::string format_message(const std::string& path, TextLocation where, const std::string& pointer,
                           const std::string& message) {
  return path + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) + ": " +
         (pointer.empty() ? "" : shown_pointer(pointer) + ": ") + message;
}

nlohmann::json parse_scene_text(const std::string& text, const std::string& path) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's byte is the 1-based position of the last character read: the one that broke the syntax.
    const TextLocation where = location_in(text, e.byte == 0 ? 0 : e.byte - 1);
    throw InputError(format_message(path, where, "", "syntax error: " + nlohmann_reason(e.what())));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number too large for a double (e.g. 1e400) is out_of_range.406, without a position: find it.
    const SourceMap map(text);
    const auto overflowing = map.overflowing_numbers();
    if (overflowing.empty()) {
      throw InputError(format_message(path, TextLocation{}, "", "syntax error: " + nlohmann_reason(e.what())));
    }
    const std::string& pointer = overflowing.front();
    throw InputError(format_message(path, map.value_location(pointer), pointer,
                                    "expected a number that fits a double, got " + map.raw(pointer)));
  }
}

}  // namespace

std::string nlohmann_reason(const std::string& what) {
  // "[json.exception.parse_error.101] parse error at line 1, column 10: syntax error while parsing value - ..."
  std::string reason = what;
  const std::size_t bracket = reason.find("] ");
  if (reason.rfind("[json.exception.", 0) == 0 && bracket != std::string::npos) {
    reason = reason.substr(bracket + 2);
    if (reason.rfind("parse error", 0) == 0) {
      const std::size_t colon = reason.find(": ");
      if (colon != std::string::npos) reason = reason.substr(colon + 2);
    }
  }
  // The message is printed after "syntax error: "; do not say it twice.
  const std::string stutter = "syntax error ";
  if (reason.rfind(stutter, 0) == 0) reason = reason.substr(stutter.size());
  return reason;
}

Document::Document(std::string text, std::string path, std::string base_dir)
    : path_(std::move(path)), base_dir_(std::move(base_dir)), root_(parse_scene_text(text, path_)), map_(text) {
  if (map_.too_deep_at()) {
    throw InputError(message_at(
        map_.location_of(*map_.too_deep_at()), "",
        "arrays and objects nested deeper than " + std::to_string(kMaxNesting) + " levels are not supported"));
  }
  if (!map_.duplicate_keys().empty()) {
    const DuplicateKey& d = map_.duplicate_keys().front();
    const TextLocation first = map_.location_of(d.first_key);
    throw InputError(message_at(
        map_.location_of(d.second_key), d.pointer,
        "repeated key; it is already given at " + std::to_string(first.line) + ":" + std::to_string(first.column)));
  }
}

std::string Document::message_at(TextLocation where, const std::string& pointer, const std::string& message) const {
  return format_message(path_, where, pointer, message);
}

std::string Document::message_at_value(const std::string& pointer, const std::string& message) const {
  return message_at(map_.value_location(pointer), pointer, message);
}

void Document::note_asset(const std::string& resolved) const {
  if (std::find(assets_.begin(), assets_.end(), resolved) == assets_.end()) assets_.push_back(resolved);
}

void Document::set_memory(const MemoryLimit& limit, bool self_collision, double base_bytes) {
  memory_limit_ = limit;
  has_self_collision_ = self_collision;
  memory_bytes_ += base_bytes;
}

void Document::charge_memory(const std::string& pointer, double bytes, const std::string& what) const {
  memory_bytes_ += bytes;
  if (memory_bytes_ > memory_limit_.bytes)
    fail(pointer, memory_problem(memory_bytes_, what + ": about " + format_bytes(bytes)));
}

std::string Document::passing_memory_problem(double bytes, const std::string& what) const {
  return memory_bytes_ + bytes > memory_limit_.bytes ? memory_problem(memory_bytes_ + bytes, what) : "";
}

std::string Document::memory_problem(double total, const std::string& what) const {
  return "this scene needs about " + format_bytes(total) + " of memory (" + what + "), more than the " +
         format_bytes(memory_limit_.bytes) + " of " + memory_limit_.source +
         (memory_limit_.source == "WEFT_MAX_MEMORY" ? "" : " (WEFT_MAX_MEMORY sets another limit)");
}

std::string Document::message_at_key(const std::string& pointer, const std::string& message) const {
  return message_at(map_.key_location(pointer), pointer, message);
}

void Document::fail(const std::string& pointer, const std::string& message) const {
  throw InputError(message_at_value(pointer, message));
}

void Document::fail_expected(const std::string& pointer, const nlohmann::json& value,
                             const std::string& expected) const {
  fail(pointer, "expected " + expected + ", got " + describe(pointer, value));
}

std::string Document::describe(const std::string& pointer, const nlohmann::json& value) const {
  switch (value.type()) {
    case nlohmann::json::value_t::object:
      return value.empty() ? "an empty object" : "an object";
    case nlohmann::json::value_t::array: {
      if (value.empty()) return "an empty array";
      // A short array reads best as written, e.g. "[1, -1]"; a long one by its length.
      const std::string raw = map_.raw(pointer);
      constexpr std::size_t kMaxShown = 60;
      if (!raw.empty() && raw.size() <= kMaxShown && raw.find('\n') == std::string::npos) return raw;
      return "an array of " + std::to_string(value.size()) + (value.size() == 1 ? " element" : " elements");
    }
    case nlohmann::json::value_t::string: {
      std::string quoted = value.dump();
      constexpr std::size_t kMaxShown = 60;
      if (quoted.size() > kMaxShown) quoted = quoted.substr(0, kMaxShown - 4) + "...\"";
      return quoted;
    }
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: {
      // As written: "1e-3" stays "1e-3" rather than becoming "0.001".
      const std::string raw = map_.raw(pointer);
      return raw.empty() ? value.dump() : raw;
    }
    default:
      return value.dump();  // true, false, null
  }
}

}  // namespace weft

#pragma once
// Where each JSON value starts in the raw text, by JSON pointer: nlohmann::json keeps no positions, so error
// messages get their line:column from this separate scan of the same text.
#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace weft {

/// A 1-based position in a text; `column` counts UTF-8 code points, so a tab or an accented letter is one column.
struct TextLocation {
  int line = 1;
  int column = 1;
};

/// A key that appears twice in one object (JSON allows it; nlohmann keeps the last, weft rejects it).
struct DuplicateKey {
  std::string pointer;         ///< pointer of the repeated member
  std::size_t first_key = 0;   ///< byte offset of the first occurrence of the key
  std::size_t second_key = 0;  ///< byte offset of the second occurrence of the key
};

/// Deepest nesting of arrays and objects mapped; a scene needs about 8 (and each level costs a pointer string).
inline constexpr std::size_t kMaxNesting = 256;

/// Byte ranges of every value of a JSON text, keyed by JSON pointer ("" is the whole document).
class SourceMap {
 public:
  /// Scans `text`, which must be JSON that nlohmann::json accepted (an optional UTF-8 BOM is skipped).
  explicit SourceMap(const std::string& text);

  /// Location of byte `offset`; an offset past the end is placed just after the last character.
  TextLocation location_of(std::size_t offset) const;
  /// Location of the first character of the value at `pointer`, or 1:1 if the pointer is not in the text.
  TextLocation value_location(const std::string& pointer) const;
  /// Location of the key naming the object member at `pointer` (its opening quote); the value's if none.
  TextLocation key_location(const std::string& pointer) const;
  /// The value's text exactly as written (e.g. `1e-3` or `"abc"`); empty if the pointer is not in the text.
  std::string raw(const std::string& pointer) const;
  /// Keys repeated within one object, in text order.
  const std::vector<DuplicateKey>& duplicate_keys() const { return duplicates_; }
  /// Byte offset of the bracket that opens level kMaxNesting + 1, if any; scanning stops there.
  std::optional<std::size_t> too_deep_at() const { return too_deep_at_; }
  /// Pointers of number tokens whose value overflows a double (nlohmann rejects them without a position).
  std::vector<std::string> overflowing_numbers() const;

 private:
  struct Entry {
    std::size_t begin = 0;    ///< byte offset of the value's first character
    std::size_t end = 0;      ///< one past its last character
    std::size_t key = npos_;  ///< byte offset of the member's key, npos_ for array elements and the root
  };
  static constexpr std::size_t npos_ = static_cast<std::size_t>(-1);

  void scan();
  std::string read_key();
  void skip_whitespace();
  void skip_string();
  void skip_token();

  std::string text_;
  std::size_t pos_ = 0;
  std::vector<std::size_t> line_starts_;
  std::unordered_map<std::string, Entry> entries_;
  std::vector<DuplicateKey> duplicates_;
  std::optional<std::size_t> too_deep_at_;
};

/// Location of byte `offset` of `text` (for texts without a map, e.g. one that failed to parse).
TextLocation location_in(const std::string& text, std::size_t offset);

/// Appends one reference token to a JSON pointer, escaping '~' as "~0" and '/' as "~1" (RFC 6901).
std::string append_pointer(const std::string& pointer, const std::string& token);

}  // namespace weft

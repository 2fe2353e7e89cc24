#include "weft/core/source_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "weft/core/check.hpp"

namespace weft {

namespace {

bool is_whitespace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Appends code point `cp` to `out` as UTF-8.
void append_utf8(std::string& out, unsigned long cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

}  // namespace

std::string append_pointer(const std::string& pointer, const std::string& token) {
  std::string out = pointer;
  out += '/';
  for (char c : token) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

TextLocation location_in(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  TextLocation where;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++where.line;
      where.column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      // UTF-8 continuation bytes (10xxxxxx) do not start a new code point.
      ++where.column;
    }
  }
  return where;
}

SourceMap::SourceMap(const std::string& text) : text_(text) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
  }
  scan();
}

TextLocation SourceMap::location_of(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  const std::size_t line_index = static_cast<std::size_t>(it - line_starts_.begin()) - 1;
  int column = 1;
  for (std::size_t i = line_starts_[line_index]; i < offset; ++i) {
    // UTF-8 continuation bytes (10xxxxxx) do not start a new code point.
    if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;
  }
  return {static_cast<int>(line_index) + 1, column};
}

TextLocation SourceMap::value_location(const std::string& pointer) const {
  const auto it = entries_.find(pointer);
  return it == entries_.end() ? TextLocation{} : location_of(it->second.begin);
}

TextLocation SourceMap::key_location(const std::string& pointer) const {
  const auto it = entries_.find(pointer);
  if (it == entries_.end()) return TextLocation{};
  return location_of(it->second.key == npos_ ? it->second.begin : it->second.key);
}

std::string SourceMap::raw(const std::string& pointer) const {
  const auto it = entries_.find(pointer);
  if (it == entries_.end()) return {};
  return text_.substr(it->second.begin, it->second.end - it->second.begin);
}

std::vector<std::string> SourceMap::overflowing_numbers() const {
  std::vector<std::pair<std::size_t, std::string>> found;
  for (const auto& [pointer, entry] : entries_) {
    const char c = text_[entry.begin];
    if (c != '-' && (c < '0' || c > '9')) continue;
    const std::string token = text_.substr(entry.begin, entry.end - entry.begin);
    if (!std::isfinite(std::strtod(token.c_str(), nullptr))) found.emplace_back(entry.begin, pointer);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> pointers;
  for (auto& f : found) pointers.push_back(std::move(f.second));
  return pointers;
}

void SourceMap::skip_whitespace() {
  while (pos_ < text_.size() && is_whitespace(text_[pos_])) ++pos_;
}

void SourceMap::skip_string() {
  WEFT_CHECK(pos_ < text_.size() && text_[pos_] == '"');
  ++pos_;
  while (pos_ < text_.size() && text_[pos_] != '"') pos_ += text_[pos_] == '\\' ? 2 : 1;
  WEFT_CHECK(pos_ < text_.size());
  ++pos_;
}

void SourceMap::skip_token() {
  // Numbers and the literals true, false, null: nlohmann has validated them, so scanning to a delimiter suffices.
  while (pos_ < text_.size() && !is_whitespace(text_[pos_]) && text_[pos_] != ',' && text_[pos_] != ']' &&
         text_[pos_] != '}') {
    ++pos_;
  }
}

std::string SourceMap::read_key() {
  WEFT_CHECK(pos_ < text_.size() && text_[pos_] == '"');
  ++pos_;
  std::string key;
  while (true) {
    WEFT_CHECK(pos_ < text_.size());
    const char c = text_[pos_++];
    if (c == '"') return key;
    if (c != '\\') {
      key += c;
      continue;
    }
    WEFT_CHECK(pos_ < text_.size());
    const char e = text_[pos_++];
    switch (e) {
      case 'b':
        key += '\b';
        break;
      case 'f':
        key += '\f';
        break;
      case 'n':
        key += '\n';
        break;
      case 'r':
        key += '\r';
        break;
      case 't':
        key += '\t';
        break;
      case 'u': {
        WEFT_CHECK(pos_ + 4 <= text_.size());
        unsigned long cp = std::strtoul(text_.substr(pos_, 4).c_str(), nullptr, 16);
        pos_ += 4;
        // A high surrogate is followed by "\uDC00".."\uDFFF" (nlohmann has checked the pairing).
        if (cp >= 0xD800 && cp <= 0xDBFF && pos_ + 6 <= text_.size() && text_[pos_] == '\\') {
          const unsigned long low = std::strtoul(text_.substr(pos_ + 2, 4).c_str(), nullptr, 16);
          cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          pos_ += 6;
        }
        append_utf8(key, cp);
        break;
      }
      default:
        key += e;
        break;  // '"', '\\' and '/'
    }
  }
}

void SourceMap::scan() {
  // Iterative, so that nesting depth costs heap, not call stack; and bounded, since each level's pointer is
  // stored for each value below it.
  struct Container {
    std::string pointer;
    bool is_object = false;
    int count = 0;  // members or elements seen so far
  };
  std::vector<Container> stack;
  if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
  skip_whitespace();

  std::string pointer;      // of the value about to be read
  std::size_t key = npos_;  // offset of its key, if it is an object member
  while (true) {
    // Read one value at pos_: a scalar completely, a container up to its first child.
    WEFT_CHECK(pos_ < text_.size());
    Entry entry;
    entry.begin = pos_;
    entry.key = key;
    const char c = text_[pos_];
    bool opened = false;
    if (c == '{' || c == '[') {
      if (stack.size() == kMaxNesting) {
        too_deep_at_ = pos_;
        return;
      }
      ++pos_;
      stack.push_back({pointer, c == '{', 0});
      opened = true;
    } else if (c == '"') {
      skip_string();
    } else {
      skip_token();
    }
    entry.end = pos_;
    entries_[pointer] = entry;

    // Find the next value to read, closing every container that ends here.
    bool have_next = false;
    while (!have_next) {
      if (stack.empty()) return;
      Container& top = stack.back();
      skip_whitespace();
      WEFT_CHECK(pos_ < text_.size());
      const char d = text_[pos_];
      const bool is_first = opened;
      opened = false;
      if (d == '}' || d == ']') {
        ++pos_;
        entries_[top.pointer].end = pos_;
        stack.pop_back();
        continue;
      }
      if (!is_first) {
        WEFT_CHECK_EQ(d, ',');
        ++pos_;
        skip_whitespace();
      }
      if (top.is_object) {
        key = pos_;
        pointer = append_pointer(top.pointer, read_key());
        const auto previous = entries_.find(pointer);
        if (previous != entries_.end() && previous->second.key != npos_) {
          duplicates_.push_back({pointer, previous->second.key, key});
        }
        skip_whitespace();
        WEFT_CHECK(pos_ < text_.size() && text_[pos_] == ':');
        ++pos_;
      } else {
        key = npos_;
        pointer = append_pointer(top.pointer, std::to_string(top.count));
      }
      ++top.count;
      skip_whitespace();
      have_next = true;
    }
  }
}

}  // namespace weft

#include "termes/core/JsonCursor.hpp"

#include <charconv>
#include <cstdlib>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"

namespace termes {

namespace {
constexpr int kMaxDepth = 64;  // hostile nesting must not overflow the stack
}

JsonCursor::JsonCursor(std::string_view text, std::string source)
    : text_(text), source_(std::move(source)) {}

void JsonCursor::skip_ws() {
  while (pos_ < text_.size()) {
    const char ch = text_[pos_];
    if (ch != ' ' && ch != '\n' && ch != '\t' && ch != '\r') break;
    ++pos_;
  }
}

char JsonCursor::peek() {
  skip_ws();
  return pos_ < text_.size() ? text_[pos_] : '\0';
}

std::string JsonCursor::path() const {
  std::string out;
  for (const auto& s : path_) {
    if (s.is_index) {
      if (s.index >= 0) out += fmt::format("[{}]", s.index);
    } else if (!s.key.empty()) {
      if (!out.empty()) out += '.';
      out += s.key;
    }
  }
  return out;
}

void JsonCursor::fail(std::string_view message) const {
  int64_t line = 1, column = 1;
  const size_t end = std::min(pos_, text_.size());
  for (size_t i = 0; i < end; ++i) {
    if (text_[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  const std::string field = path();
  throw InputError(source_, line, column,
                   field.empty() ? std::string(message) : fmt::format("{}: {}", field, message));
}

void JsonCursor::expect(char ch, std::string_view what) {
  if (peek() != ch) {
    if (pos_ >= text_.size()) fail(fmt::format("unexpected end of input; expected {}", what));
    fail(fmt::format("expected {}", what));
  }
  ++pos_;
}

void JsonCursor::begin_object() {
  if (path_.size() >= kMaxDepth) fail("nested too deeply");
  expect('{', "an object '{'");
  path_.push_back({false, {}, 0, true});
}

bool JsonCursor::next_key(std::string& key) {
  Segment& s = path_.back();
  if (peek() == '}') {
    ++pos_;
    path_.pop_back();
    return false;
  }
  if (!s.first) expect(',', "',' or '}'");
  s.first = false;
  s.key.clear();
  key = read_string();
  path_.back().key = key;
  expect(':', "':'");
  return true;
}

void JsonCursor::begin_array() {
  if (path_.size() >= kMaxDepth) fail("nested too deeply");
  expect('[', "an array '['");
  path_.push_back({true, {}, -1, true});
}

bool JsonCursor::next_item() {
  Segment& s = path_.back();
  if (peek() == ']') {
    ++pos_;
    path_.pop_back();
    return false;
  }
  if (!s.first) expect(',', "',' or ']'");
  s.first = false;
  ++s.index;
  return true;
}

bool JsonCursor::at_array() { return peek() == '['; }
bool JsonCursor::at_null() { return peek() == 'n'; }

std::string JsonCursor::read_string() {
  expect('"', "a string");
  std::string out;
  while (true) {
    if (pos_ >= text_.size()) fail("unterminated string");
    const char ch = text_[pos_++];
    if (ch == '"') return out;
    if (static_cast<unsigned char>(ch) < 0x20) {
      --pos_;
      fail("control character in a string");
    }
    if (ch != '\\') {
      out += ch;
      continue;
    }
    if (pos_ >= text_.size()) fail("unterminated string");
    const char esc = text_[pos_++];
    switch (esc) {
      case '"': out += '"'; break;
      case '\\': out += '\\'; break;
      case '/': out += '/'; break;
      case 'b': out += '\b'; break;
      case 'f': out += '\f'; break;
      case 'n': out += '\n'; break;
      case 'r': out += '\r'; break;
      case 't': out += '\t'; break;
      case 'u': {
        if (pos_ + 4 > text_.size()) fail("truncated \\u escape");
        unsigned code = 0;
        const auto* first = text_.data() + pos_;
        auto [p, ec] = std::from_chars(first, first + 4, code, 16);
        if (ec != std::errc() || p != first + 4) fail("bad \\u escape");
        pos_ += 4;
        // Enough for the ASCII names our formats use; anything else is kept as UTF-8.
        if (code < 0x80) {
          out += static_cast<char>(code);
        } else if (code < 0x800) {
          out += static_cast<char>(0xC0 | (code >> 6));
          out += static_cast<char>(0x80 | (code & 0x3F));
        } else {
          out += static_cast<char>(0xE0 | (code >> 12));
          out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
          out += static_cast<char>(0x80 | (code & 0x3F));
        }
        break;
      }
      default: --pos_; fail("bad escape in a string");
    }
  }
}

int64_t JsonCursor::read_int(int64_t lo, int64_t hi) {
  skip_ws();
  const char* first = text_.data() + pos_;
  const char* last = text_.data() + text_.size();
  int64_t value = 0;
  auto [p, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range) fail("integer out of range");
  if (ec != std::errc() || p == first) fail("expected an integer");
  if (p < last && (*p == '.' || *p == 'e' || *p == 'E'))
    fail("expected an integer, not a fraction");
  if (value < lo || value > hi) fail(fmt::format("{} is outside [{}, {}]", value, lo, hi));
  pos_ = static_cast<size_t>(p - text_.data());
  return value;
}

double JsonCursor::read_number() {
  skip_ws();
  const size_t start = pos_;
  while (pos_ < text_.size()) {
    const char ch = text_[pos_];
    if ((ch >= '0' && ch <= '9') || ch == '-' || ch == '+' || ch == '.' || ch == 'e' || ch == 'E')
      ++pos_;
    else
      break;
  }
  if (pos_ == start) fail("expected a number");
  const std::string token(text_.substr(start, pos_ - start));
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size()) {
    pos_ = start;
    fail("malformed number");
  }
  return value;
}

void JsonCursor::skip_value() { skip_value_at(static_cast<int>(path_.size())); }

void JsonCursor::skip_value_at(int depth) {
  if (depth >= kMaxDepth) fail("nested too deeply");
  const char ch = peek();
  if (ch == '{') {
    begin_object();
    std::string key;
    while (next_key(key)) skip_value_at(depth + 1);
  } else if (ch == '[') {
    begin_array();
    while (next_item()) skip_value_at(depth + 1);
  } else if (ch == '"') {
    read_string();
  } else if (text_.substr(pos_, 4) == "true" || text_.substr(pos_, 4) == "null") {
    pos_ += 4;
  } else if (text_.substr(pos_, 5) == "false") {
    pos_ += 5;
  } else {
    read_number();
  }
}

void JsonCursor::expect_end() {
  skip_ws();
  if (pos_ != text_.size()) fail("unexpected data after the end of the document");
}

}  // namespace termes

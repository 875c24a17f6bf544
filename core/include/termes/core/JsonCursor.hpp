#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace termes {

/// A small pull parser for the project's JSON formats. It never builds a
/// document, so multi-gigabyte plans stream through in constant extra
/// memory, and every error names the source, line, column and the field
/// path (e.g. `actions[12][1]`) where it happened.
class JsonCursor {
 public:
  JsonCursor(std::string_view text, std::string source);

  /// Expects `{`. Then call next_key() until it returns false.
  void begin_object();
  /// Reads the next member's key (and its `:`), or consumes `}` and returns false.
  bool next_key(std::string& key);
  /// Expects `[`. Then call next_item() until it returns false.
  void begin_array();
  /// Moves to the next element, or consumes `]` and returns false.
  bool next_item();
  /// True if the next value is an array (`[`), without consuming it.
  bool at_array();
  bool at_null();

  std::string read_string();
  int64_t read_int(int64_t lo, int64_t hi);
  double read_number();
  void skip_value();
  /// Expects only whitespace to remain.
  void expect_end();

  /// Throws InputError at the current position, prefixed by the field path.
  [[noreturn]] void fail(std::string_view message) const;
  /// The current field path, e.g. `workspace.rows` or `actions[3][0]`.
  std::string path() const;

 private:
  struct Segment {
    bool is_index;
    std::string key;
    int64_t index;
    bool first;
  };
  void skip_ws();
  char peek();
  void expect(char ch, std::string_view what);
  void skip_value_at(int depth);

  std::string_view text_;
  std::string source_;
  size_t pos_ = 0;
  std::vector<Segment> path_;
};

}  // namespace termes

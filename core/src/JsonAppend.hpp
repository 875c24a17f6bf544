#pragma once
// Internal to termes_core: the small text appenders that every JSON writer
// shares, so plan and schedule files spell numbers and cells the same way.
#include <charconv>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <string>

#include "termes/core/HeightMap.hpp"
#include "termes/core/InputError.hpp"

namespace termes::detail {

/// Appends `v` in decimal, without the locale or allocation of fmt/iostreams.
inline void append_int(std::string& out, int64_t v) {
  char buf[24];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, p);
}

/// Appends a linear cell of `g` as `[row,col]`.
inline void append_cell(std::string& out, const Grid& g, int32_t cell) {
  out += '[';
  append_int(out, g.row(cell));
  out += ',';
  append_int(out, g.col(cell));
  out += ']';
}

/// Text built in memory and handed to a stream in chunks of about 1 MiB, so
/// writing a file of millions of lines never holds all of it at once.
class ChunkedText {
 public:
  explicit ChunkedText(std::ostream& sink) : sink_(sink) { text_.reserve(kChunk + 4096); }
  std::string& text() { return text_; }
  /// Hands the text over once it has grown past a chunk.
  void flush_if_full() {
    if (text_.size() >= kChunk) finish();
  }
  /// Hands over whatever is left.
  void finish() {
    sink_.write(text_.data(), static_cast<std::streamsize>(text_.size()));
    text_.clear();
  }

 private:
  static constexpr size_t kChunk = size_t{1} << 20;
  std::ostream& sink_;
  std::string text_;
};

/// Runs `emit(stream)` into the file at `path`, or standard output for "-";
/// an InputError names the file if it cannot be opened or written.
template <class Emit>
void write_to_path(const std::string& path, Emit&& emit) {
  if (path == "-") {
    emit(std::cout);
    std::cout.flush();
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path, "cannot open for writing");
  emit(out);
  if (!out.flush()) throw InputError(path, "write failed");
}

}  // namespace termes::detail

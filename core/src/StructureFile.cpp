#include "termes/core/StructureFile.hpp"

#include <vector>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"

namespace termes {

namespace {
bool is_space(char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f'; }
bool is_digit(char ch) { return ch >= '0' && ch <= '9'; }

std::string describe(char ch) {
  const auto u = static_cast<unsigned char>(ch);
  if (u >= 0x21 && u < 0x7f) return fmt::format("'{}'", ch);
  return fmt::format("byte 0x{:02x}", u);
}
}  // namespace

HeightMap parse_structure(std::string_view text, const std::string& source) {
  if (static_cast<int64_t>(text.size()) > limits::kMaxStructureBytes)
    throw InputError(source,
                     fmt::format("larger than the limit of {} bytes", limits::kMaxStructureBytes));
  std::vector<int32_t> values;
  int64_t cols = -1, rows = 0, first_row_line = 0;
  int64_t line = 1;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view row = text.substr(pos, end - pos);
    int64_t count = 0;
    size_t i = 0;
    while (i < row.size()) {
      const char ch = row[i];
      if (is_space(ch)) {
        ++i;
        continue;
      }
      if (ch == '#') break;
      const auto column = static_cast<int64_t>(i) + 1;
      if (ch == '-' && i + 1 < row.size() && is_digit(row[i + 1]))
        throw InputError(source, line, column,
                         "negative height; heights must be non-negative integers");
      if (!is_digit(ch))
        throw InputError(
            source, line, column,
            fmt::format("unexpected {}; expected a non-negative integer", describe(ch)));
      int64_t value = 0;
      size_t j = i;
      while (j < row.size() && is_digit(row[j])) {
        value = value * 10 + (row[j] - '0');
        if (value > limits::kMaxHeight)
          throw InputError(
              source, line, column,
              fmt::format("height {}{} is above the limit of {}", row.substr(i, j - i + 1),
                          j + 1 < row.size() && is_digit(row[j + 1]) ? "..." : "",
                          limits::kMaxHeight));
        ++j;
      }
      if (j < row.size() && !is_space(row[j]) && row[j] != '#')
        throw InputError(
            source, line, static_cast<int64_t>(j) + 1,
            fmt::format("unexpected {} in a number; heights must be integers", describe(row[j])));
      values.push_back(static_cast<int32_t>(value));
      if (++count > limits::kMaxInputSide)
        throw InputError(source, line, column,
                         fmt::format("more than {} values on one row", limits::kMaxInputSide));
      i = j;
    }
    if (count > 0) {
      if (cols < 0) {
        cols = count;
        first_row_line = line;
        if (cols > limits::kMaxInputSide)
          throw InputError(
              source, line, 0,
              fmt::format("{} columns, above the limit of {}", cols, limits::kMaxInputSide));
      } else if (count != cols) {
        throw InputError(source, line, 0,
                         fmt::format("row has {} values, but the row on line {} has {}", count,
                                     first_row_line, cols));
      }
      if (++rows > limits::kMaxInputSide)
        throw InputError(source, line, 0, fmt::format("more than {} rows", limits::kMaxInputSide));
    }
    if (end == text.size()) break;
    pos = end + 1;
    ++line;
  }
  if (rows == 0) throw InputError(source, "empty matrix: no rows of heights");
  HeightMap heights(rows, cols);
  std::copy(values.begin(), values.end(), heights.data());
  return heights;
}

HeightMap read_structure(const std::string& path) {
  const std::string text = read_file_limited(path, limits::kMaxStructureBytes);
  return parse_structure(text, path == "-" ? "<stdin>" : path);
}

std::string format_structure(const HeightMap& heights) {
  std::string out;
  for (Eigen::Index r = 0; r < heights.rows(); ++r) {
    for (Eigen::Index c = 0; c < heights.cols(); ++c) {
      if (c) out += ' ';
      out += std::to_string(heights(r, c));
    }
    out += '\n';
  }
  return out;
}

}  // namespace termes

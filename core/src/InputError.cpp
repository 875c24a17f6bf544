#include "termes/core/InputError.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>

#include <fmt/format.h>

namespace termes {

namespace {
std::string locate(const std::string& source, int64_t line, int64_t column) {
  if (line <= 0) return source;
  if (column <= 0) return fmt::format("{}:{}", source, line);
  return fmt::format("{}:{}:{}", source, line, column);
}
}  // namespace

InputError::InputError(const std::string& source, int64_t line, int64_t column,
                       const std::string& message)
    : std::runtime_error(locate(source, line, column) + ": " + message) {}

InputError::InputError(const std::string& source, const std::string& message)
    : std::runtime_error(source + ": " + message) {}

std::string read_file_limited(const std::string& path, int64_t max_bytes) {
  std::string data;
  auto slurp = [&](std::istream& in, const std::string& name) {
    char buffer[1 << 16];
    while (in) {
      in.read(buffer, sizeof buffer);
      data.append(buffer, static_cast<size_t>(in.gcount()));
      if (static_cast<int64_t>(data.size()) > max_bytes)
        throw InputError(name, fmt::format("larger than the limit of {} bytes", max_bytes));
    }
  };
  if (path == "-") {
    slurp(std::cin, "<stdin>");
    return data;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, fmt::format("cannot open: {}", std::strerror(errno)));
  in.seekg(0, std::ios::end);
  const auto size = static_cast<int64_t>(in.tellg());
  if (size > max_bytes)
    throw InputError(path,
                     fmt::format("{} bytes, larger than the limit of {} bytes", size, max_bytes));
  in.seekg(0, std::ios::beg);
  if (size > 0) data.reserve(static_cast<size_t>(size));
  slurp(in, path);
  return data;
}

}  // namespace termes

#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace termes {

/// Bad user input: a one-line message that names the source, line, column
/// and field. The command line turns it into exit status 2.
class InputError : public std::runtime_error {
 public:
  /// `line` and `column` are 1-based; 0 means "not applicable".
  InputError(const std::string& source, int64_t line, int64_t column, const std::string& message);
  /// An error about the source as a whole (missing file, too large, ...).
  InputError(const std::string& source, const std::string& message);
};

/// Reads a whole file into memory, refusing files larger than `max_bytes`.
/// A path of "-" reads standard input.
std::string read_file_limited(const std::string& path, int64_t max_bytes);

}  // namespace termes

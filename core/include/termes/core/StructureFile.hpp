#pragma once
#include <string>
#include <string_view>

#include "termes/core/HeightMap.hpp"

namespace termes {

/// Parses a structure file: one matrix row per line, non-negative integers
/// separated by whitespace, blank lines and `#` comments skipped. Throws
/// InputError naming `source`, line and column on anything else.
HeightMap parse_structure(std::string_view text, const std::string& source);

/// Reads and parses a structure file ("-" is standard input).
HeightMap read_structure(const std::string& path);

/// Writes a height map in the structure file format.
std::string format_structure(const HeightMap& heights);

}  // namespace termes

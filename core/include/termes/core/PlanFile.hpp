#pragma once
#include <string>
#include <string_view>

#include "termes/core/Plan.hpp"

namespace termes {

/// Format tag of the single-robot plan file.
inline constexpr std::string_view kPlanFormat = "termes-plan/1";

/// Serialises a plan as `termes-plan/1` JSON (one action per line).
std::string format_plan(const Plan& plan);
/// Writes format_plan() to `path` ("-" is standard output).
void write_plan(const Plan& plan, const std::string& path);

/// Parses `termes-plan/1` JSON. Structural errors (types, ranges, sizes, a
/// stats block that disagrees with the actions) throw InputError; whether
/// the plan is legal is the checker's business, not the reader's.
Plan parse_plan(std::string_view text, const std::string& source);
Plan read_plan(const std::string& path);
/// Whether `path` holds a plan rather than a structure: its first non-blank
/// character is '{'. Standard input ("-") is never taken for a plan, so that
/// it is read only once.
bool is_plan_file(const std::string& path);

/// Appends a height map as a JSON array of rows.
void append_matrix_json(std::string& out, const HeightMap& m);
/// Reads a JSON array of equal-length rows of heights in [0, kMaxHeight].
class JsonCursor;
HeightMap read_matrix_json(JsonCursor& json);

}  // namespace termes

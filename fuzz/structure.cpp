// Fuzz target: the structure file parser that `termes plan` reads its input
// with (read_structure -> parse_structure). Any byte string must either
// parse into a height map within core/Limits.hpp or be refused with an
// InputError; what parses must survive format_structure unchanged.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "FuzzCheck.hpp"
#include "termes/core/InputError.hpp"
#include "termes/core/Limits.hpp"
#include "termes/core/StructureFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace termes;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  HeightMap h;
  try {
    h = parse_structure(text, "fuzz");
  } catch (const InputError& e) {
    FUZZ_CHECK(std::string_view(e.what()).starts_with("fuzz"), "errors name their source");
    return 0;
  }
  FUZZ_CHECK(h.rows() >= 1 && h.cols() >= 1, "an empty matrix is refused");
  FUZZ_CHECK(h.rows() <= limits::kMaxInputSide && h.cols() <= limits::kMaxInputSide,
             "sides within kMaxInputSide");
  FUZZ_CHECK(h.minCoeff() >= 0 && h.maxCoeff() <= limits::kMaxHeight,
             "heights within [0, kMaxHeight]");
  const std::string again = format_structure(h);
  const HeightMap back = parse_structure(again, "fuzz-roundtrip");
  FUZZ_CHECK(back == h, "format_structure then parse_structure is the identity");
  return 0;
}

# cmake -DINPUT=file -DOUTPUT=header -DNAME=identifier -P EmbedFile.cmake
# Writes `inline constexpr char NAME[] = {...};` (NUL-terminated) and
# `NAME_size`, so that a file of any length compiles without tripping
# -Woverlength-strings.
file(READ ${INPUT} hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
string(REGEX REPLACE "(([^,]*,){16})" "\\1\n  " bytes "${bytes}")
file(WRITE ${OUTPUT}.tmp
  "// Generated from ${INPUT} by EmbedFile.cmake; do not edit.\n#pragma once\n#include <cstddef>\n\n"
  "inline constexpr char ${NAME}[] = {\n  ${bytes}'\\0'};\n"
  "inline constexpr std::size_t ${NAME}_size = ${size};\n")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.tmp)

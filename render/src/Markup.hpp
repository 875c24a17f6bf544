#pragma once
// Internal to termes_render: text that goes into SVG or HTML.
#include <string>
#include <string_view>

namespace termes::render::detail {

/// Escapes the five characters that are markup in XML and HTML, so a
/// structure's or schedule's name shows as text in a title or a legend.
inline std::string markup_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += ch;
    }
  }
  return out;
}

}  // namespace termes::render::detail

#pragma once
// Text that goes into SVG or HTML: the pictures, the replay page and the
// live dashboard.
#include <string>
#include <string_view>

namespace termes::render {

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

/// Replaces every `marker` in a page template with `value` (the pages are
/// edited as real HTML files with @NAME@ placeholders).
inline void fill_in(std::string& page, std::string_view marker, std::string_view value) {
  for (size_t at = page.find(marker); at != std::string::npos;
       at = page.find(marker, at + value.size()))
    page.replace(at, marker.size(), value);
}

}  // namespace termes::render

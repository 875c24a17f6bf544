#pragma once
// A tiny XML scan for reading back the SVG and HTML that termes::render
// writes: elements with their attributes, text and parent, in document
// order. Enough for well-formed output; not a general XML parser.
#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace termes::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;  ///< character data directly inside it
  int parent = -1;

  bool has(const std::string& a) const { return attrs.count(a) != 0; }
  const std::string& attr(const std::string& a) const {
    const auto it = attrs.find(a);
    if (it == attrs.end()) throw std::runtime_error("<" + name + "> has no attribute " + a);
    return it->second;
  }
  double num(const std::string& a) const { return std::stod(attr(a)); }
  int integer(const std::string& a) const { return std::stoi(attr(a)); }
  /// True if the class attribute holds `cls` as a whole word.
  bool is(std::string_view cls) const {
    const auto it = attrs.find("class");
    if (it == attrs.end()) return false;
    std::istringstream words(it->second);
    std::string w;
    while (words >> w)
      if (w == cls) return true;
    return false;
  }
};

class XmlDoc {
 public:
  explicit XmlDoc(std::string_view text) {
    std::vector<int> open;
    size_t i = 0;
    while (i < text.size()) {
      if (text[i] != '<') {
        const size_t end = text.find('<', i);
        if (!open.empty())
          elements[static_cast<size_t>(open.back())].text +=
              std::string(text.substr(i, end == std::string_view::npos ? end : end - i));
        if (end == std::string_view::npos) break;
        i = end;
        continue;
      }
      if (text.compare(i, 4, "<!--") == 0) {
        i = need(text, text.find("-->", i)) + 3;
      } else if (text.compare(i, 2, "<?") == 0 || text.compare(i, 2, "<!") == 0) {
        i = need(text, text.find('>', i)) + 1;
      } else if (text.compare(i, 2, "</") == 0) {
        const size_t end = need(text, text.find('>', i));
        const std::string name(text.substr(i + 2, end - i - 2));
        if (open.empty() || elements[static_cast<size_t>(open.back())].name != name)
          throw std::runtime_error("unbalanced </" + name + ">");
        open.pop_back();
        i = end + 1;
        // Script and style bodies are text, not markup.
      } else {
        XmlElement e;
        e.parent = open.empty() ? -1 : open.back();
        size_t j = i + 1;
        while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) &&
               text[j] != '>' && text[j] != '/')
          ++j;
        e.name = std::string(text.substr(i + 1, j - i - 1));
        bool self_closing = false;
        for (;;) {
          while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
          if (j >= text.size()) throw std::runtime_error("unterminated <" + e.name);
          if (text[j] == '>') {
            ++j;
            break;
          }
          if (text.compare(j, 2, "/>") == 0) {
            self_closing = true;
            j += 2;
            break;
          }
          const size_t eq = need(text, text.find('=', j));
          const std::string key(text.substr(j, eq - j));
          const char quote = text[eq + 1];
          const size_t close = need(text, text.find(quote, eq + 2));
          e.attrs[key] = std::string(text.substr(eq + 2, close - eq - 2));
          j = close + 1;
        }
        elements.push_back(std::move(e));
        const int index = static_cast<int>(elements.size()) - 1;
        if (!self_closing) {
          const std::string& name = elements.back().name;
          if (name == "script" || name == "style") {
            const size_t end = need(text, text.find("</" + name, j));
            elements.back().text = std::string(text.substr(j, end - j));
            j = need(text, text.find('>', end)) + 1;
          } else {
            open.push_back(index);
          }
        }
        i = j;
      }
    }
    if (!open.empty()) throw std::runtime_error("unclosed <" + elements[open.back()].name + ">");
  }

  std::vector<XmlElement> elements;

  /// Elements with class `cls`, optionally only those of tag `name`.
  std::vector<const XmlElement*> with_class(std::string_view cls,
                                            std::string_view name = "") const {
    std::vector<const XmlElement*> out;
    for (const XmlElement& e : elements)
      if (e.is(cls) && (name.empty() || e.name == name)) out.push_back(&e);
    return out;
  }
  std::vector<const XmlElement*> children(const XmlElement& parent) const {
    std::vector<const XmlElement*> out;
    const int index = static_cast<int>(&parent - elements.data());
    for (const XmlElement& e : elements)
      if (e.parent == index) out.push_back(&e);
    return out;
  }
  const XmlElement* by_id(std::string_view id) const {
    for (const XmlElement& e : elements)
      if (e.has("id") && e.attr("id") == id) return &e;
    return nullptr;
  }

 private:
  static size_t need(std::string_view text, size_t pos) {
    if (pos == std::string_view::npos || pos >= text.size())
      throw std::runtime_error("truncated markup");
    return pos;
  }
};

struct Point {
  double x = 0, y = 0;
};

/// The points of a polygon's `points` attribute.
inline std::vector<Point> polygon_points(const XmlElement& e) {
  std::vector<Point> pts;
  std::istringstream in(e.attr("points"));
  std::string pair;
  while (in >> pair) {
    const size_t comma = pair.find(',');
    pts.push_back({std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1))});
  }
  return pts;
}

inline Point centroid(const std::vector<Point>& pts) {
  Point c;
  for (const Point& p : pts)
    c.x += p.x / static_cast<double>(pts.size()), c.y += p.y / static_cast<double>(pts.size());
  return c;
}

}  // namespace termes::test

#include "termes/planner/TreeKind.hpp"

#include <array>

#include <fmt/format.h>

#include "termes/core/InputError.hpp"

namespace termes::planner {

namespace {
constexpr std::array kKinds = {TreeKind::Tbt,     TreeKind::Rbr, TreeKind::RbrLast, TreeKind::Cbc,
                               TreeKind::CbcLast, TreeKind::Mst, TreeKind::Rmst};
}

std::string_view tree_name(TreeKind kind) {
  switch (kind) {
    case TreeKind::Rbr: return "rbr";
    case TreeKind::RbrLast: return "rbr-last";
    case TreeKind::Cbc: return "cbc";
    case TreeKind::CbcLast: return "cbc-last";
    case TreeKind::Tbt: return "tbt";
    case TreeKind::Mst: return "mst";
    case TreeKind::Rmst: return "rmst";
    case TreeKind::Search: return "search";
  }
  return "?";
}

std::optional<TreeKind> parse_tree_kind(std::string_view name) {
  for (TreeKind k : kKinds)
    if (tree_name(k) == name) return k;
  if (name == tree_name(TreeKind::Search)) return TreeKind::Search;
  return std::nullopt;
}

std::span<const TreeKind> all_tree_kinds() { return kKinds; }

std::string tree_names() {
  std::string s;
  for (TreeKind k : kKinds) s += std::string(tree_name(k)) + ", ";
  return s + std::string(tree_name(TreeKind::Search));
}

TreeKind tree_kind_or_throw(std::string_view name) {
  const auto kind = parse_tree_kind(name);
  if (!kind)
    throw InputError("--tree",
                     fmt::format("unknown tree \"{}\"; choose one of {}", name, tree_names()));
  return *kind;
}

}  // namespace termes::planner

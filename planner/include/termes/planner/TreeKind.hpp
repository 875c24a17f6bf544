#pragma once
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace termes::planner {

/// The outer-loop strategies of Kumar'14: which spanning tree of G to use.
enum class TreeKind { Rbr, RbrLast, Cbc, CbcLast, Tbt, Mst, Rmst, Search };

/// Command-line name of a strategy ("rbr", "rbr-last", ...).
std::string_view tree_name(TreeKind kind);
std::optional<TreeKind> parse_tree_kind(std::string_view name);
/// The paper's strategies, in the order tables print them (not Search).
std::span<const TreeKind> all_tree_kinds();
/// Every name parse_tree_kind() accepts, comma-separated, for help texts.
std::string tree_names();
/// The strategy called `name` (a --tree value), or an InputError on
/// "--tree" listing the names.
TreeKind tree_kind_or_throw(std::string_view name);

}  // namespace termes::planner

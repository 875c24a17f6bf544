#pragma once
#include "termes/core/Plan.hpp"
#include "termes/planner/Workspace.hpp"

namespace termes::planner {

/// The naive tower-by-tower baseline (Kumar'14, Problem Formulation). The
/// paper says only that each tower of height h gets its own ramp of heights
/// h-1..1, which is then taken down, for O(h^2) operations. Our reading:
/// towers are built from the bottom-right corner, row by row upwards and
/// right to left within a row; a tower at (i, j) gets a straight ramp on
/// (i, j-h+1 .. j-1), reached from the top edge down column j-h+1 (a tower
/// of height 1 is reached down its own column). Everything on those cells is
/// still unbuilt, so the inner loop on that chain alone is legal, and each
/// tower costs exactly h + 2 * (1 + ... + h-1) = h^2. Every action carries
/// its explicit route; the plan's parent array is the cbc tree.
Plan tower_by_tower(const Workspace& ws);

}  // namespace termes::planner

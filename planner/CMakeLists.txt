# termes_planner: the tree-based planner of Kumar, Jung and Koenig (ICAPS
# 2014). Plain C++, no middleware.
add_library(termes_planner
  src/BlockReuse.cpp
  src/ExactSolver.cpp
  src/IncrementalTree.cpp
  src/LowerBounds.cpp
  src/MarkerLists.cpp
  src/PlanGeneration.cpp
  src/Reconfiguration.cpp
  src/Planner.cpp
  src/RootedTree.cpp
  src/SpanningTrees.cpp
  src/TaskGraph.cpp
  src/UncongestedSchedule.cpp
  src/TowerByTower.cpp
  src/TreeSearch.cpp
  src/TreeKind.cpp
  src/TrimmedWorkspace.cpp
  src/Workspace.cpp)
add_library(termes::planner ALIAS termes_planner)
target_include_directories(termes_planner PUBLIC include)
target_link_libraries(termes_planner PUBLIC termes::core Threads::Threads PRIVATE fmt::fmt Boost::headers termes_warnings)

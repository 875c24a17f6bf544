#pragma once
#include <iosfwd>
#include <string>

namespace termes::bench {

/// Settings shared by the `termes bench` tables.
struct BenchOptions {
  std::string data_dir;         ///< where table2's structures live
  bool check = true;            ///< run the plan checker on every plan (a failure fails the bench)
  double search_seconds = 1.0;  ///< quality: time limit of each search
  int32_t instances = 100;      ///< quality: instances per 15x15 distribution
  /// table1 and robots: also draw the results to this .svg or .png file.
  std::string plot;
};

/// Regenerates the paper's Table 1 (10x10, max height 15, 10..90 % empty, 5
/// seeds each) and prints our medians beside the paper's, then the shape
/// checks of the planner-core issue. Returns 0, or 1 if a plan was illegal.
int run_table1(std::ostream& out, const BenchOptions& options);

/// Table 2: the shipped building models and small shapes, every tree.
int run_table2(std::ostream& out, const BenchOptions& options);

/// The speed targets: rmst on 10x10 H15, rmst on 200x200 H15, and the
/// `termes plan` command on 1000x1000 H15 with its JSON written, measured as
/// a child process (wall time and peak memory). `self` is the termes binary.
int run_scale(std::ostream& out, const BenchOptions& options, const std::string& self);

/// The plan-quality targets: tree search against rmst on the Table 1
/// distribution and on 15x15 instances, against the exact optimum on every
/// 2x2 instance with heights up to 3, and on a 100x100 instance.
int run_quality(std::ostream& out, const BenchOptions& options);

/// The multi-robot targets: makespan, speed-up and the lower bound for teams
/// of 1 to 32 robots on the Table 2 models and Table 1 random instances,
/// the tree chosen for makespan, and the task-size trade-off. Returns 0, or
/// 1 if a schedule or plan was illegal.
int run_robots(std::ostream& out, const BenchOptions& options);

}  // namespace termes::bench

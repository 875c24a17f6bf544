#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "termes/dds/Node.hpp"

namespace termes::world_node {

/// Settings of termes launch.
struct LaunchOptions {
  std::string input;
  int32_t robots = 8;
  int32_t agents = 0;                         ///< agent processes; 0 = one per robot, at most 8
  double time_scale = 0.001;                  ///< passed to the agents
  dds::NodeOptions node;                      ///< domain, profile and run bound of every child
  std::vector<std::string> coordinator_args;  ///< extra options, e.g. --tree mst
  bool json = false;                          ///< print the results as one JSON object
  double grace_seconds = 3;                   ///< between SIGTERM and SIGKILL at teardown
  /// DDS Security for every node: with node.security_dir, its files (which
  /// must hold an agent-F-L identity for each agent of this launch); without,
  /// a fresh CA and identities made by make_certs into the launch's
  /// temporary folder, gone when the launch ends.
  bool secure = false;
  std::string make_certs;  ///< deploy/security/make-certs.sh; empty = the source tree's
  /// The coordinator serves the live dashboard here (--http HOST:PORT), if set.
  std::string http;
  /// Passed to the coordinator in its environment (TERMES_HTTP_TOKEN), never
  /// on its command line; empty: the coordinator reads that variable itself.
  std::string http_token;
};

/// termes launch: a whole fleet on this host, as separate processes of
/// `self` (the termes binary): the world, the agents, then the coordinator.
/// Shows a progress line (from rt/termes/build_progress) when stdout is a
/// terminal. When the coordinator exits, or on SIGINT/SIGTERM, tears the
/// rest down (SIGTERM, then SIGKILL after the grace period) and removes
/// Fast DDS shared-memory files that no live process holds. Prints the
/// coordinator's and the world's summary lines (or JSON) and returns the
/// coordinator's exit status. With `secure`, every node runs with DDS
/// Security (--security-dir); missing security files are exit status 2.
int run_launch(const LaunchOptions& options, const std::string& self);

/// Removes Fast DDS shared-memory files left by dead processes: with
/// `fastdds shm clean` where that tool is installed, else by deleting the
/// /dev/shm/fastrtps_* and /dev/shm/sem.fastrtps_* files no live process
/// has mapped. Returns how many files it removed itself (0 when the tool
/// did the work).
int clean_fastdds_shm();

}  // namespace termes::world_node

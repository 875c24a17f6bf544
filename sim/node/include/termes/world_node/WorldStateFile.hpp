#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "termes/core/HeightMap.hpp"
#include "termes/dds/Messages.hpp"

namespace termes::world_node {

/// Format tag of the world node's durable state.
inline constexpr const char* kWorldStateFormat = "termes-world/1";

/// What termes world keeps on disk so that it can restart where it stood:
///   {"format":"termes-world/1","heights":[[...],...],"tick":T,"version":V,
///    "rejected":N,"robots":[[id,row,col,carrying01,sequence],...],
///    "changes":[...],"journal_bytes":J,"last_change":[robot,row,col,delta]}

/// (row = col = -1 off-grid; changes: blocks placed or removed per cell,
/// row-major; journal_bytes only when there is a journal).
struct WorldStateFile {
  HeightMap heights;
  int64_t tick = 0;
  uint64_t version = 0;
  uint64_t rejected = 0;
  std::vector<dds::WorldRobot> robots;
  std::vector<uint32_t> changes;  ///< per cell, row-major; empty = none counted
  /// Bytes of the journal (STATE.journal) that this state includes; a
  /// restored world cuts the journal back to this length.
  uint64_t journal_bytes = 0;
  /// The last block placed or removed (the world state on the wire names
  /// it whenever version > 0).
  std::optional<dds::WorldChange> last_change;
};

/// Writes `state` to `path` durably: to a temporary file next to it,
/// flushed to the disk, renamed over `path`, and the directory flushed too
/// (so the rename itself survives a power loss); a crash leaves the old
/// state or the new, never half of one. Throws InputError if it cannot.
void save_world_state(const WorldStateFile& state, const std::string& path);
/// Reads what save_world_state wrote; throws InputError naming the line,
/// column and field of anything malformed.
WorldStateFile load_world_state(const std::string& path);

}  // namespace termes::world_node

#pragma once
// The type supports a fleet participant registers: the generated ones,
// hardened against hostile payloads.
#include <atomic>
#include <cstdint>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "termes/msg/ActionResultPubSubTypes.h"
#include "termes/msg/AssignmentPubSubTypes.h"
#include "termes/msg/BuildProgressPubSubTypes.h"
#include "termes/msg/CoordinatorPresencePubSubTypes.h"
#include "termes/msg/RobotStatePubSubTypes.h"
#include "termes/msg/WorldStatePubSubTypes.h"

namespace termes::dds {

/// Sets a sample's key to -1 (a presence's to 0), which every from_wire
/// refuses.
inline void poison(termes::msg::dds_::RobotState_& m) { m.robot_id(-1); }
inline void poison(termes::msg::dds_::Assignment_& m) { m.robot_id(-1); }
inline void poison(termes::msg::dds_::ActionResult_& m) { m.robot_id(-1); }
inline void poison(termes::msg::dds_::WorldState_& m) { m.world_id(-1); }
inline void poison(termes::msg::dds_::BuildProgress_& m) { m.coordinator_id(-1); }
inline void poison(termes::msg::dds_::CoordinatorPresence_& m) { m.instance(0); }

/// Payloads that failed to deserialize in this process, over every type.
inline std::atomic<uint64_t>& undecodable_samples() {
  static std::atomic<uint64_t> count{0};
  return count;
}

/// A generated PubSubType whose deserialize never throws. fastddsgen's own
/// catches only NotEnoughMemoryException, so a bad encapsulation header
/// throws BadParamException through Fast DDS's receive thread and ends the
/// process (found by fuzz/dds.cpp: the five bytes 00 01 01 00 00). Fast DDS
/// 2.9 may still hand the reader a sample whose deserialize returned false,
/// with fields left over from the previous one, so a failure also poisons
/// the sample's key, and from_wire refuses it like any other bad sample.
template <class PubSubType, class Msg>
class GuardedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      ok = false;
    }
    if (!ok) {
      poison(*static_cast<Msg*>(data));
      undecodable_samples().fetch_add(1, std::memory_order_relaxed);
    }
    return ok;
  }
};

using RobotStateType =
    GuardedType<termes::msg::dds_::RobotState_PubSubType, termes::msg::dds_::RobotState_>;
using AssignmentType =
    GuardedType<termes::msg::dds_::Assignment_PubSubType, termes::msg::dds_::Assignment_>;
using ActionResultType =
    GuardedType<termes::msg::dds_::ActionResult_PubSubType, termes::msg::dds_::ActionResult_>;
using WorldStateType =
    GuardedType<termes::msg::dds_::WorldState_PubSubType, termes::msg::dds_::WorldState_>;
using BuildProgressType =
    GuardedType<termes::msg::dds_::BuildProgress_PubSubType, termes::msg::dds_::BuildProgress_>;
using CoordinatorPresenceType = GuardedType<termes::msg::dds_::CoordinatorPresence_PubSubType,
                                            termes::msg::dds_::CoordinatorPresence_>;

}  // namespace termes::dds

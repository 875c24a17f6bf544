#pragma once
// What the DDS fuzz target and its seed generator share: the layout of an
// input (one byte naming the message type, then the serialized payload
// exactly as it travels: encapsulation header and CDR), and the build the
// coordinator part of the target drives.
#include <cstdint>
#include <cstring>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "termes/core/Plan.hpp"
#include "termes/core/StructureFile.hpp"
#include "termes/dds/GuardedType.hpp"
#include "termes/dds/Topics.hpp"
#include "termes/msg/ActionResultPubSubTypes.h"
#include "termes/msg/AssignmentPubSubTypes.h"
#include "termes/msg/BuildProgressPubSubTypes.h"
#include "termes/msg/CoordinatorPresencePubSubTypes.h"
#include "termes/msg/RobotStatePubSubTypes.h"
#include "termes/msg/WorldStatePubSubTypes.h"
#include "termes/planner/Planner.hpp"

namespace termes::fuzz {

/// The first byte of an input, modulo the number of topics, names the
/// topic whose message the rest is: a new topic is fuzzed as soon as the
/// target handles it.
using WireKind = dds::Topic;
inline constexpr int kWireKinds = static_cast<int>(dds::kTopics.size());

/// The plan whose workspace the samples are decoded against, and which the
/// coordinator part resumes: small, so that a resumed build takes
/// milliseconds.
inline const Plan& fixture_plan() {
  static const Plan plan = planner::make_plan(parse_structure("1 2\n0 1\n", "fixture"));
  return plan;
}

/// Serializes `sample` with its generated PubSubType, as a DataWriter does.
template <class PubSubType, class Msg>
std::vector<uint8_t> serialize(const Msg& sample) {
  PubSubType type;
  const uint32_t size = type.getSerializedSizeProvider(const_cast<Msg*>(&sample))();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  if (!type.serialize(const_cast<Msg*>(&sample), &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

/// Deserializes `bytes` into `sample` with the type support a fleet
/// participant registers (termes::dds::GuardedType over the generated
/// PubSubType), as a DataReader does: into the reader's reused sample.
/// Fast DDS 2.9's take ignores what deserialize returns, so the result is
/// only reported; a failure has poisoned the sample's key, and from_wire
/// must refuse it. No exception is caught here: one escaping is the bug
/// GuardedType exists to stop (fuzz/regressions/dds/bad-encapsulation.bin).
template <class PubSubType, class Msg>
bool deserialize(const uint8_t* data, size_t size, Msg& sample) {
  dds::GuardedType<PubSubType, Msg> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  return type.deserialize(&payload, &sample);
}

}  // namespace termes::fuzz

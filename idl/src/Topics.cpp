#include "termes/dds/Topics.hpp"

#include <algorithm>

#include "Duration.hpp"

namespace termes::dds {
namespace {

struct TopicQos {
  bool reliable = true;
  bool transient_local = true;
  int32_t depth = 1;
  int32_t max_instances = kMaxRobotInstances;
  bool robot_state = false;  ///< deadline and liveliness, see writer_qos()
};

TopicQos qos_of(Topic topic) {
  switch (topic) {
    case Topic::RobotState:
      return {.reliable = false, .transient_local = false, .robot_state = true};
    case Topic::Assignment: return {};
    case Topic::ActionResult: return {.transient_local = false, .depth = kResultDepth};
    case Topic::WorldState: return {.max_instances = kMaxBuildInstances};
    case Topic::BuildProgress: return {.max_instances = kMaxBuildInstances};
    case Topic::CoordinatorPresence: return {.max_instances = kMaxBuildInstances};
  }
  return {};
}

/// The policies writers and readers share.
template <class Qos>
Qos common_qos(Topic topic) {
  const TopicQos q = qos_of(topic);
  Qos qos;
  qos.reliability().kind =
      q.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      q.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = q.depth;
  qos.resource_limits().max_instances = q.max_instances;
  qos.resource_limits().max_samples_per_instance = q.depth;
  qos.resource_limits().max_samples = q.max_instances * q.depth;
  // Preallocate for a modest fleet; histories grow on demand up to the limits.
  qos.resource_limits().allocated_samples = std::min(q.max_instances * q.depth, 64);
  if (q.robot_state) {
    qos.deadline().period = to_duration(kRobotStateDeadline);
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = to_duration(kRobotLivelinessLease);
  }
  return qos;
}

}  // namespace

std::string_view topic_name(Topic topic) {
  switch (topic) {
    case Topic::RobotState: return "rt/termes/robot_state";
    case Topic::Assignment: return "rt/termes/assignment";
    case Topic::ActionResult: return "rt/termes/action_result";
    case Topic::WorldState: return "rt/termes/world_state";
    case Topic::BuildProgress: return "rt/termes/build_progress";
    case Topic::CoordinatorPresence: return "rt/termes/coordinator_presence";
  }
  return "";
}

std::string_view type_name(Topic topic) {
  switch (topic) {
    case Topic::RobotState: return "termes::msg::dds_::RobotState_";
    case Topic::Assignment: return "termes::msg::dds_::Assignment_";
    case Topic::ActionResult: return "termes::msg::dds_::ActionResult_";
    case Topic::WorldState: return "termes::msg::dds_::WorldState_";
    case Topic::BuildProgress: return "termes::msg::dds_::BuildProgress_";
    case Topic::CoordinatorPresence: return "termes::msg::dds_::CoordinatorPresence_";
  }
  return "";
}

fdds::DataWriterQos writer_qos(Topic topic) {
  auto qos = common_qos<fdds::DataWriterQos>(topic);
  if (qos_of(topic).reliable) {
    // Fast DDS heartbeats every 3 s by default, so a lost fragment could
    // stall a lockstep tick that long; the fleet's samples are small and few.
    qos.reliable_writer_qos().times.heartbeatPeriod = to_duration(kReliableHeartbeat);
  }
  if (qos_of(topic).robot_state) {
    // WLP asserts automatic liveliness this often; well inside the lease.
    qos.liveliness().announcement_period = to_duration(kRobotLivelinessLease / 4);
  }
  return qos;
}

fdds::DataReaderQos reader_qos(Topic topic) { return common_qos<fdds::DataReaderQos>(topic); }

}  // namespace termes::dds

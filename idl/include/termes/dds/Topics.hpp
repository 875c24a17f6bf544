#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <string_view>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

/// Every topic name, type name and QoS choice of the termes fleet, in one
/// place (after rmf_traffic_ros2's StandardNames.hpp). Names follow the ROS 2
/// DDS conventions, so a ROS 2 node can subscribe to rt/termes/robot_state
/// with termes/msg/RobotState without a bridge.
namespace termes::dds {

namespace fdds = eprosima::fastdds::dds;

/// The fleet's topics.
enum class Topic : uint8_t {
  RobotState,
  Assignment,
  ActionResult,
  WorldState,
  BuildProgress,
  CoordinatorPresence,
};

inline constexpr std::array<Topic, 6> kTopics = {Topic::RobotState,    Topic::Assignment,
                                                 Topic::ActionResult,  Topic::WorldState,
                                                 Topic::BuildProgress, Topic::CoordinatorPresence};

/// The DDS topic name: "rt/" (the ROS 2 prefix for topics) + "termes/" + the
/// message in snake case, e.g. "rt/termes/robot_state".
std::string_view topic_name(Topic topic);
/// The registered type name, as fastddsgen's getName() spells it for
/// `module termes { module msg { module dds_ { struct X_ ...` and as ROS 2
/// expects for termes/msg/X: "termes::msg::dds_::RobotState_".
std::string_view type_name(Topic topic);

/// Most robots (keys) the per-robot topics hold at once. Fast DDS defaults to
/// 10 instances and silently refuses an 11th key's samples, so every keyed
/// topic raises it; 1024 covers any fleet one coordinator can drive.
inline constexpr int32_t kMaxRobotInstances = 1024;
/// Most worlds or coordinators the world-state and progress topics hold:
/// one per build running on the domain.
inline constexpr int32_t kMaxBuildInstances = 64;

/// How many recent results per robot a results reader keeps: a robot that
/// reports a burst of results while the coordinator is busy loses none.
inline constexpr int32_t kResultDepth = 8;

/// A robot publishes its state at least this often (DEADLINE on the robot
/// state topic), so a state stream that stalls is noticed per robot.
inline constexpr std::chrono::milliseconds kRobotStateDeadline{500};
/// AUTOMATIC liveliness lease of robot-state writers: a robot whose process
/// dies (or whose link drops) is reported not alive after this long.
inline constexpr std::chrono::milliseconds kRobotLivelinessLease{1000};
/// Discovery lease of a participant: a crashed participant is forgotten, and
/// its writers unmatched, after this long. Announcements go out four times
/// per lease.
inline constexpr std::chrono::milliseconds kParticipantLease{1000};

/// Heartbeat period of every reliable writer: the longest a lost sample
/// waits for its repair.
inline constexpr std::chrono::milliseconds kReliableHeartbeat{100};

/// How long a coordinator listens for another one's presence (and for its
/// own to be heard) before it publishes anything of a build: discovery and
/// the transient-local presence sample take well under this on one host
/// or a LAN (tests/dds: the second coordinator hears the first within
/// ~0.1 s). A coordinator that died is never heard: its sample dies with
/// its writer, whatever the discovery lease.
inline constexpr std::chrono::milliseconds kCoordinatorDiscovery{1000};

/// DataWriter QoS of `topic`:
/// - Assignment: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per robot. The
///   coordinator has at most one outstanding assignment per robot (it sends
///   the next after the previous one's result), so depth 1 loses nothing,
///   and a robot that (re)joins late is handed exactly its current
///   assignment; sequence numbers make the re-delivery harmless.
/// - WorldState: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per world. Each
///   sample is the whole height map, so only the latest matters, and a late
///   joiner starts from it (version says how far along it is).
/// - RobotState: BEST_EFFORT, VOLATILE, KEEP_LAST 1 per robot, with a
///   kRobotStateDeadline deadline and AUTOMATIC liveliness leased for
///   kRobotLivelinessLease. State is sent often and only the newest counts,
///   so a lost sample is replaced, never retransmitted; deadline and
///   liveliness tell a stalled stream from a dead robot.
/// - ActionResult: RELIABLE, VOLATILE, KEEP_LAST kResultDepth per robot.
///   Results are events the coordinator must see, hence reliable and a few
///   deep; but they are not state: a coordinator that restarts rebuilds from
///   the world state and each robot's state (whose sequence_number is the
///   last assignment it executed), so old results are not replayed to it.
/// - BuildProgress: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per coordinator,
///   so a dashboard that starts late shows the current progress at once.
/// - CoordinatorPresence: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1 per
///   coordinator process (keyed by a random instance id), so a coordinator
///   that starts later is handed every live one's presence on matching; a
///   dead one's sample is gone with its writer (instance NOT_ALIVE_NO_WRITERS
///   once its participant's lease ends). Ownership stays SHARED: EXCLUSIVE
///   would make readers ignore the weaker coordinator's assignments, but not
///   stop it, and a dead owner would hold the topic until its lease ends.
/// Reliable writers heartbeat every kReliableHeartbeat.
/// Every keyed topic raises max_instances (see kMaxRobotInstances) and keeps
/// max_samples = max_instances * max_samples_per_instance, as Fast DDS
/// refuses to create an entity with fewer.
fdds::DataWriterQos writer_qos(Topic topic);
/// DataReaderQos of `topic`: the same choices as writer_qos, so that every
/// reader matches every writer (a reader's deadline and lease are no
/// shorter than the writer's, its reliability and durability no stronger).
fdds::DataReaderQos reader_qos(Topic topic);

}  // namespace termes::dds

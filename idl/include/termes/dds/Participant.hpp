#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "termes/dds/Endpoints.hpp"
#include "termes/dds/Topics.hpp"

namespace termes::dds {

/// How a participant reaches its peers.
enum class TransportProfile : uint8_t {
  /// Fast DDS's builtin transports: shared memory within the host, UDPv4
  /// elsewhere, multicast discovery. For robots and coordinators.
  Default,
  /// UDPv4 on 127.0.0.1 only, with unicast discovery to the local ports of
  /// the domain; no shared memory and no data sharing, so nothing is left in
  /// /dev/shm and runs on different domains never see each other. For tests.
  Loopback,
  /// The participant profile "termes_participant" of a Fast DDS XML file
  /// (ParticipantOptions::xml_file), e.g. deploy/profiles/*.xml: shared
  /// memory only, or a discovery-server client for several hosts. The
  /// discovery lease and the name still come from ParticipantOptions.
  Xml,
};

/// The participant profile a Fast DDS XML file must define for Xml.
inline constexpr const char* kXmlParticipantProfile = "termes_participant";

/// Highest DDS domain id: the RTPS port mapping (7400 + 250 * domain + ...)
/// leaves the 16-bit port range past it.
inline constexpr uint32_t kMaxDomainId = 232;

/// DDS Security (issue 7): the files of one participant's identity, as
/// paths (Participant makes them file:// URIs for Fast DDS's builtin
/// PKI-DH, Access-Permissions and AES-GCM-GMAC plugins).
/// deploy/security/make-certs.sh writes them; deploy/security/README.md says
/// what each is.
struct SecurityFiles {
  std::string identity_ca;     ///< CA that signed every identity certificate (PEM)
  std::string certificate;     ///< this participant's identity certificate (PEM)
  std::string private_key;     ///< its private key (PEM, unencrypted)
  std::string permissions_ca;  ///< CA that signed governance and permissions (PEM)
  std::string governance;      ///< the domain's signed governance (S/MIME)
  std::string permissions;     ///< this participant's signed permissions (S/MIME)
};

/// The files make-certs.sh writes under `dir` for `identity` (world,
/// coordinator, observer, or agent-F-L for an agent of robots F..L):
/// DIR/ca.pem as both CAs, DIR/governance.p7s, and DIR/IDENTITY/{cert.pem,
/// key.pem,permissions.p7s}.
SecurityFiles security_files_in(const std::string& dir, const std::string& identity);
/// The identity make-certs.sh names an agent process of robots
/// first..first+count-1: "agent-F-L".
std::string agent_identity(int32_t first, int32_t count);
/// "" if every file of `files` can be read; otherwise the first that
/// cannot, and why, e.g. "/x/ca.pem: No such file or directory".
std::string unreadable_security_file(const SecurityFiles& files);

/// The partition robot `robot`'s state and results travel in on a secure
/// fleet: "robot/N", or "P/robot/N" under partition P. A participant's
/// permissions grant it the partitions of the robots it owns, so access
/// control (which checks topics and partitions, never keys) decides per
/// robot who may write its state; see RobotWriterGuard for the key.
std::string robot_partition(const std::string& partition, int32_t robot);

/// Everything a Participant is built from.
struct ParticipantOptions {
  uint32_t domain_id = 0;  ///< 0..kMaxDomainId
  TransportProfile transport = TransportProfile::Default;
  std::string xml_file;  ///< for TransportProfile::Xml
  /// Discovery lease: a participant that stops announcing itself for this
  /// long is dropped and its writers unmatched.
  std::chrono::milliseconds lease = kParticipantLease;
  std::string name = "termes";
  /// Empty: the default partition, as ROS 2 uses. Otherwise this
  /// participant's writers and readers only match peers in the same one.
  std::string partition;
  /// DDS Security: authenticate with these files, and obey (and make peers
  /// obey) their governance and permissions. Unset: no security, and no
  /// secure participant will talk to this one.
  std::optional<SecurityFiles> security;
  /// The robots this participant speaks for (an agent's). With security,
  /// its robot-state and result writers publish in these robots'
  /// partitions (robot_partition), and its robot-state and result readers
  /// read every robot's partition; without, unused.
  std::vector<int32_t> robots;
};

/// A failure to set up DDS entities: the message says which and why.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParticipantEvents;

/// The DomainParticipantQos a Participant is created with: the transport,
/// discovery, lease and security of `options`. For a peer that needs a
/// DomainParticipant of its own on a fleet's domain (a test playing a
/// broken or hostile robot, a bridge) and must still find the nodes.
fdds::DomainParticipantQos participant_qos(const ParticipantOptions& options);

/// One DomainParticipant with every fleet type registered and every topic of
/// Topics.hpp created, plus one publisher and one subscriber. Construction
/// throws DdsError rather than leave a half-made participant; destruction
/// deletes every entity it created (delete_contained_entities), so the
/// writers and readers it handed out die with it.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on `topic` with writer_qos(topic). `listener`, if any, must
  /// outlive this participant.
  fdds::DataWriter& create_writer(Topic topic, fdds::DataWriterListener* listener = nullptr,
                                  const fdds::StatusMask& mask = fdds::StatusMask::all());
  /// A reader on `topic` with reader_qos(topic). `listener`, if any, must
  /// outlive this participant.
  fdds::DataReader& create_reader(Topic topic, fdds::DataReaderListener* listener = nullptr,
                                  const fdds::StatusMask& mask = fdds::StatusMask::all());

  /// Typed writer and reader on the topic of `Msg` (see TopicOf).
  template <class Msg>
  Writer<Msg> writer(fdds::DataWriterListener* listener = nullptr) {
    return Writer<Msg>(create_writer(TopicOf<Msg>::value, listener));
  }
  /// With security, a robot-state or result reader drops samples whose
  /// robot_id their writer may not speak for (RobotWriterGuard).
  template <class Msg>
  Reader<Msg> reader(fdds::DataReaderListener* listener = nullptr) {
    constexpr Topic topic = TopicOf<Msg>::value;
    return Reader<Msg>(create_reader(topic, listener),
                       robot_written(topic) ? robot_writers_.get() : nullptr);
  }

  /// Whether robots write `topic` (robot state and results): on a secure
  /// fleet those travel in per-robot partitions.
  static constexpr bool robot_written(Topic topic) {
    return topic == Topic::RobotState || topic == Topic::ActionResult;
  }
  /// What discovery has learnt of robot writers; null without security.
  RobotWriterGuard* robot_writers() const { return robot_writers_.get(); }

  fdds::DomainParticipant& domain_participant() const { return *participant_; }
  fdds::Topic& topic(Topic topic) const { return *topics_[static_cast<size_t>(topic)]; }
  const ParticipantOptions& options() const { return options_; }

  /// Deletes every entity now. A node calls this first in its destructor:
  /// its listener members die before this participant member does, and a
  /// Fast DDS thread must not call a destroyed listener in between.
  void close() { teardown(); }

 private:
  void teardown();

  ParticipantOptions options_;
  /// Secure only: the robot writers discovery has seen, and the listener
  /// that tells it. Both outlive participant_ (teardown deletes it first).
  std::unique_ptr<RobotWriterGuard> robot_writers_;
  std::unique_ptr<ParticipantEvents> events_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  /// Secure only: the publisher in this participant's robots' partitions and
  /// the subscriber to every robot's partition (robot_written topics).
  fdds::Publisher* robot_publisher_ = nullptr;
  fdds::Subscriber* robot_subscriber_ = nullptr;
  std::array<fdds::Topic*, kTopics.size()> topics_{};
};

/// Sends Fast DDS's own log (which goes to stdout by default) to stderr, so
/// that a node's stdout carries only its output. Process-wide; call it
/// before creating participants.
void route_fastdds_log_to_stderr();

}  // namespace termes::dds

#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <fastdds/dds/core/status/StatusMask.hpp>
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
};

/// A failure to set up DDS entities: the message says which and why.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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
  template <class Msg>
  Reader<Msg> reader(fdds::DataReaderListener* listener = nullptr) {
    return Reader<Msg>(create_reader(TopicOf<Msg>::value, listener));
  }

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
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::array<fdds::Topic*, kTopics.size()> topics_{};
};

/// Sends Fast DDS's own log (which goes to stdout by default) to stderr, so
/// that a node's stdout carries only its output. Process-wide; call it
/// before creating participants.
void route_fastdds_log_to_stderr();

}  // namespace termes::dds

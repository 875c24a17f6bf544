#include "termes/dds/Participant.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string_view>

#include <fmt/format.h>

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include "Duration.hpp"
#include "termes/dds/GuardedType.hpp"

namespace termes::dds {

namespace {
/// "robot/", or "P/robot/" under partition P.
std::string robot_partition_prefix(const std::string& partition) {
  return partition.empty() ? "robot/" : partition + "/robot/";
}
}  // namespace

/// Tells the participant's RobotWriterGuard which robots each discovered
/// writer of robot state or results publishes for, from its partitions.
class ParticipantEvents : public fdds::DomainParticipantListener {
 public:
  ParticipantEvents(RobotWriterGuard& guard, const std::string& partition)
      : guard_(guard), prefix_(robot_partition_prefix(partition)) {}
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    const eprosima::fastrtps::rtps::InstanceHandle_t handle(info.info.guid());
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      guard_.removed(handle);
      return;
    }
    std::vector<int32_t> robots;
    for (const std::string& name : info.info.m_qos.m_partition.names()) {
      // Exactly "P/robot/N": a pattern or a longer name speaks for no robot.
      if (name.size() <= prefix_.size() || name.compare(0, prefix_.size(), prefix_) != 0) continue;
      const std::string digits = name.substr(prefix_.size());
      if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
        continue;
      robots.push_back(std::stoi(digits));
    }
    guard_.discovered(handle, std::move(robots));
  }

 private:
  RobotWriterGuard& guard_;
  std::string prefix_;
};

std::string robot_partition(const std::string& partition, int32_t robot) {
  return robot_partition_prefix(partition) + std::to_string(robot);
}

SecurityFiles security_files_in(const std::string& dir, const std::string& identity) {
  const std::filesystem::path d = std::filesystem::absolute(dir);
  const std::filesystem::path who = d / identity;
  return {.identity_ca = (d / "ca.pem").string(),
          .certificate = (who / "cert.pem").string(),
          .private_key = (who / "key.pem").string(),
          .permissions_ca = (d / "ca.pem").string(),
          .governance = (d / "governance.p7s").string(),
          .permissions = (who / "permissions.p7s").string()};
}

std::string agent_identity(int32_t first, int32_t count) {
  return fmt::format("agent-{}-{}", first, first + count - 1);
}

std::string unreadable_security_file(const SecurityFiles& files) {
  for (const std::string* path : {&files.identity_ca, &files.certificate, &files.private_key,
                                  &files.permissions_ca, &files.governance, &files.permissions}) {
    if (path->empty()) return "a DDS Security file path is empty";
    std::error_code ec;
    if (std::filesystem::is_directory(*path, ec)) return *path + ": is a directory";
    std::ifstream f(*path);
    if (!f || f.peek() == std::ifstream::traits_type::eof()) {
      return fmt::format("{}: {}", *path, f ? "empty" : std::strerror(errno));
    }
  }
  return "";
}

namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

/// Peers a loopback participant announces itself to: the discovery ports of
/// participant ids 0..N-1 on its domain. Ids are handed out per process and
/// skip ports in use, so this covers a dozen processes with a few
/// participants each; a participant beyond the range is still found, by the
/// announcements it sends to the ones inside it.
constexpr uint32_t kLoopbackPeerRange = 32;

template <class PubSubType>
void register_type(fdds::DomainParticipant& participant, Topic topic) {
  fdds::TypeSupport type(new PubSubType());
  if (type.get_type_name() != type_name(topic)) {
    throw DdsError(fmt::format("generated type is named {}; Topics.hpp says {}",
                               type.get_type_name(), type_name(topic)));
  }
  if (type.register_type(&participant) != ReturnCode::RETCODE_OK) {
    throw DdsError(fmt::format("cannot register type {}", type_name(topic)));
  }
}

}  // namespace

fdds::DomainParticipantQos participant_qos(const ParticipantOptions& options) {
  fdds::DomainParticipantQos qos;
  if (options.transport == TransportProfile::Xml) {
    // Loaded before the participant exists: Fast DDS applies XML profiles
    // only then.
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (factory->load_XML_profiles_file(options.xml_file) != ReturnCode::RETCODE_OK) {
      throw DdsError(fmt::format("cannot load the Fast DDS XML profiles in {}", options.xml_file));
    }
    if (factory->get_participant_qos_from_profile(kXmlParticipantProfile, qos) !=
        ReturnCode::RETCODE_OK) {
      throw DdsError(fmt::format("{} has no participant profile named \"{}\"", options.xml_file,
                                 kXmlParticipantProfile));
    }
  }
  qos.name(options.name);
  if (options.security) {
    const SecurityFiles& f = *options.security;
    if (const std::string bad = unreadable_security_file(f); !bad.empty()) {
      throw DdsError("cannot read a DDS Security file: " + bad);
    }
    const auto uri = [](const std::string& path) {
      return "file://" + std::filesystem::absolute(path).string();
    };
    auto& props = qos.properties().properties();
    props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
    props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
    props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca",
                       uri(f.permissions_ca));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
    props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
    props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = to_duration(options.lease);
  discovery.leaseDuration_announcementperiod = to_duration(options.lease / 4);
  if (options.transport == TransportProfile::Loopback) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    udp->maxInitialPeersRange = kLoopbackPeerRange;
    qos.transport().user_transports.push_back(udp);
    qos.transport().use_builtin_transports = false;  // no shared memory, no default UDPv4

    Locator_t localhost;  // port 0: Fast DDS fills in the domain's well-known ports
    localhost.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(localhost, 127, 0, 0, 1);
    auto& builtin = qos.wire_protocol().builtin;
    builtin.initialPeersList.push_back(localhost);
    // A unicast metatraffic locator and no multicast one: discovery never
    // relies on multicast, which the loopback interface often lacks.
    builtin.metatrafficUnicastLocatorList.push_back(localhost);
    qos.wire_protocol().default_unicast_locator_list.push_back(localhost);
  }
  return qos;
}

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  // Fast DDS 2.9 calls exit() (!) when a domain's ports would pass 65535.
  if (options.domain_id > kMaxDomainId) {
    throw DdsError(
        fmt::format("DDS domain {} is outside [0, {}]", options.domain_id, kMaxDomainId));
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  const fdds::DomainParticipantQos qos = participant_qos(options);
  if (options.security) {
    robot_writers_ = std::make_unique<RobotWriterGuard>();
    events_ = std::make_unique<ParticipantEvents>(*robot_writers_, options.partition);
  }
  // Discovery callbacks are not masked; StatusMask::none() keeps the
  // entities' own statuses with their own listeners.
  participant_ =
      factory->create_participant(options.domain_id, qos, events_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError(fmt::format("cannot create a DDS participant on domain {}{}", options.domain_id,
                               options.security
                                   ? " (with DDS Security: Fast DDS's log above says why; are the "
                                     "certificate, key and permissions from one make-certs.sh run?)"
                                   : ""));
  }
  try {
    register_type<RobotStateType>(*participant_, Topic::RobotState);
    register_type<AssignmentType>(*participant_, Topic::Assignment);
    register_type<ActionResultType>(*participant_, Topic::ActionResult);
    register_type<WorldStateType>(*participant_, Topic::WorldState);
    register_type<BuildProgressType>(*participant_, Topic::BuildProgress);
    register_type<CoordinatorPresenceType>(*participant_, Topic::CoordinatorPresence);
    for (Topic t : kTopics) {
      topics_[static_cast<size_t>(t)] = participant_->create_topic(
          std::string(topic_name(t)), std::string(type_name(t)), fdds::TOPIC_QOS_DEFAULT);
      if (topics_[static_cast<size_t>(t)] == nullptr) {
        throw DdsError(fmt::format("cannot create topic {}", topic_name(t)));
      }
    }
    fdds::PublisherQos pub_qos;
    fdds::SubscriberQos sub_qos;
    if (!options.partition.empty()) {
      pub_qos.partition().push_back(options.partition.c_str());
      sub_qos.partition().push_back(options.partition.c_str());
    }
    publisher_ = participant_->create_publisher(pub_qos);
    subscriber_ = participant_->create_subscriber(sub_qos);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      throw DdsError("cannot create the DDS publisher and subscriber");
    }
    if (options.security) {
      // Robot state and results travel in per-robot partitions, which
      // access control can grant robot by robot (it cannot see keys).
      if (!options.robots.empty()) {
        fdds::PublisherQos robot_pub_qos;
        for (int32_t r : options.robots) {
          robot_pub_qos.partition().push_back(robot_partition(options.partition, r).c_str());
        }
        robot_publisher_ = participant_->create_publisher(robot_pub_qos);
      }
      fdds::SubscriberQos robot_sub_qos;
      robot_sub_qos.partition().push_back(
          (robot_partition_prefix(options.partition) + "*").c_str());
      robot_subscriber_ = participant_->create_subscriber(robot_sub_qos);
      if ((!options.robots.empty() && robot_publisher_ == nullptr) ||
          robot_subscriber_ == nullptr) {
        throw DdsError(
            "cannot create the DDS publisher and subscriber of the robots' partitions "
            "(does this identity's permissions grant them?)");
      }
    }
  } catch (...) {
    teardown();
    throw;
  }
}

Participant::~Participant() { teardown(); }

void Participant::teardown() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
  publisher_ = nullptr;
  subscriber_ = nullptr;
  topics_ = {};
}

fdds::DataWriter& Participant::create_writer(Topic topic, fdds::DataWriterListener* listener,
                                             const fdds::StatusMask& mask) {
  fdds::DataWriterQos qos = writer_qos(topic);
  // Data sharing would hand samples over in shared memory, past the crypto
  // plugin: off with security.
  if (options_.transport == TransportProfile::Loopback || options_.security) {
    qos.data_sharing().off();
  }
  fdds::Publisher* publisher = publisher_;
  if (options_.security && robot_written(topic)) {
    if (robot_publisher_ == nullptr) {
      throw DdsError(fmt::format(
          "cannot create a writer on {}: on a secure fleet only a participant that owns "
          "robots writes it (ParticipantOptions::robots)",
          topic_name(topic)));
    }
    publisher = robot_publisher_;
  }
  fdds::DataWriter* writer = publisher->create_datawriter(&this->topic(topic), qos, listener, mask);
  if (writer == nullptr) {
    throw DdsError(
        fmt::format("cannot create a writer on {}{}", topic_name(topic),
                    options_.security ? " (do this identity's permissions allow it?)" : ""));
  }
  return *writer;
}

fdds::DataReader& Participant::create_reader(Topic topic, fdds::DataReaderListener* listener,
                                             const fdds::StatusMask& mask) {
  fdds::DataReaderQos qos = reader_qos(topic);
  if (options_.transport == TransportProfile::Loopback || options_.security) {
    qos.data_sharing().off();
  }
  fdds::Subscriber* subscriber =
      options_.security && robot_written(topic) ? robot_subscriber_ : subscriber_;
  fdds::DataReader* reader =
      subscriber->create_datareader(&this->topic(topic), qos, listener, mask);
  if (reader == nullptr) {
    throw DdsError(
        fmt::format("cannot create a reader on {}{}", topic_name(topic),
                    options_.security ? " (do this identity's permissions allow it?)" : ""));
  }
  return *reader;
}

void route_fastdds_log_to_stderr() {
  auto consumer = std::make_unique<fdds::StdoutErrConsumer>();
  consumer->stderr_threshold(fdds::Log::Kind::Info);  // everything to stderr
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::move(consumer));
}

}  // namespace termes::dds

#include "termes/dds/Participant.hpp"

#include <memory>
#include <string_view>

#include <fmt/format.h>

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include "Duration.hpp"

namespace termes::dds {
namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

/// Peers a loopback participant announces itself to: the discovery ports of
/// participant ids 0..N-1 on its domain. Ids are handed out per process and
/// skip ports in use, so this covers a dozen processes with a few
/// participants each; a participant beyond the range is still found, by the
/// announcements it sends to the ones inside it.
constexpr uint32_t kLoopbackPeerRange = 32;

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

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  // Fast DDS 2.9 calls exit() (!) when a domain's ports would pass 65535.
  if (options.domain_id > kMaxDomainId) {
    throw DdsError(
        fmt::format("DDS domain {} is outside [0, {}]", options.domain_id, kMaxDomainId));
  }
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  participant_ = factory->create_participant(options.domain_id, participant_qos(options));
  if (participant_ == nullptr) {
    throw DdsError(fmt::format("cannot create a DDS participant on domain {}", options.domain_id));
  }
  try {
    register_type<wire::RobotState_PubSubType>(*participant_, Topic::RobotState);
    register_type<wire::Assignment_PubSubType>(*participant_, Topic::Assignment);
    register_type<wire::ActionResult_PubSubType>(*participant_, Topic::ActionResult);
    register_type<wire::WorldState_PubSubType>(*participant_, Topic::WorldState);
    register_type<wire::BuildProgress_PubSubType>(*participant_, Topic::BuildProgress);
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
  if (options_.transport == TransportProfile::Loopback) qos.data_sharing().off();
  fdds::DataWriter* writer =
      publisher_->create_datawriter(&this->topic(topic), qos, listener, mask);
  if (writer == nullptr) {
    throw DdsError(fmt::format("cannot create a writer on {}", topic_name(topic)));
  }
  return *writer;
}

fdds::DataReader& Participant::create_reader(Topic topic, fdds::DataReaderListener* listener,
                                             const fdds::StatusMask& mask) {
  fdds::DataReaderQos qos = reader_qos(topic);
  if (options_.transport == TransportProfile::Loopback) qos.data_sharing().off();
  fdds::DataReader* reader =
      subscriber_->create_datareader(&this->topic(topic), qos, listener, mask);
  if (reader == nullptr) {
    throw DdsError(fmt::format("cannot create a reader on {}", topic_name(topic)));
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

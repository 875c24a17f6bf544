// Topics.hpp: names follow the ROS 2 conventions and match what fastddsgen
// generates; the QoS is what the header documents, and Fast DDS accepts it.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "dds/DdsTest.hpp"
#include "termes/dds/Participant.hpp"
#include "termes/dds/Topics.hpp"

namespace termes::dds {
namespace {

template <class PubSubType, class Msg>
void expect_generated(Topic topic) {
  PubSubType type;
  EXPECT_EQ(type.getName(),
            type_name(topic));  // fastddsgen 2.3.0 spells it "termes::msg::dds_::X_"
  EXPECT_TRUE(type.m_isGetKeyDefined) << type_name(topic) << " has no @key member";
  EXPECT_TRUE(Msg::isKeyDefined());
}

TEST(DdsTopics, GeneratedTypesAreKeyedAndNamedLikeRos2) {
  expect_generated<wire::RobotState_PubSubType, wire::RobotState_>(Topic::RobotState);
  expect_generated<wire::Assignment_PubSubType, wire::Assignment_>(Topic::Assignment);
  expect_generated<wire::ActionResult_PubSubType, wire::ActionResult_>(Topic::ActionResult);
  expect_generated<wire::WorldState_PubSubType, wire::WorldState_>(Topic::WorldState);
  expect_generated<wire::BuildProgress_PubSubType, wire::BuildProgress_>(Topic::BuildProgress);
  expect_generated<wire::CoordinatorPresence_PubSubType, wire::CoordinatorPresence_>(
      Topic::CoordinatorPresence);
}

TEST(DdsTopics, NamesAreDistinctAndRos2Prefixed) {
  std::set<std::string_view> names;
  for (Topic t : kTopics) {
    const std::string_view name = topic_name(t);
    EXPECT_EQ(name.substr(0, 10), "rt/termes/") << name;
    EXPECT_EQ(type_name(t).substr(0, 19), "termes::msg::dds_::") << type_name(t);
    EXPECT_EQ(type_name(t).back(), '_');
    names.insert(name);
  }
  EXPECT_EQ(names.size(), kTopics.size());
  EXPECT_EQ(topic_name(Topic::RobotState), "rt/termes/robot_state");
  EXPECT_EQ(topic_name(Topic::CoordinatorPresence), "rt/termes/coordinator_presence");
}

TEST(DdsTopics, QosIsAsDocumented) {
  for (Topic t :
       {Topic::Assignment, Topic::WorldState, Topic::BuildProgress, Topic::CoordinatorPresence}) {
    const auto w = writer_qos(t);
    const auto r = reader_qos(t);
    EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << topic_name(t);
    EXPECT_EQ(r.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS) << topic_name(t);
    EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS) << topic_name(t);
    EXPECT_EQ(r.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS) << topic_name(t);
    EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(w.history().depth, 1);
    EXPECT_EQ(r.history().depth, 1);
  }
  const auto state = writer_qos(Topic::RobotState);
  EXPECT_EQ(state.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader_qos(Topic::RobotState).reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(state.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(state.deadline().period, eprosima::fastrtps::Duration_t(0, 500'000'000));
  EXPECT_EQ(state.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(state.liveliness().lease_duration, eprosima::fastrtps::Duration_t(1, 0));
  EXPECT_LT(state.liveliness().announcement_period, state.liveliness().lease_duration);
  EXPECT_EQ(reader_qos(Topic::RobotState).liveliness().lease_duration,
            state.liveliness().lease_duration);

  const auto results = writer_qos(Topic::ActionResult);
  EXPECT_EQ(results.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(results.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(results.history().depth, kResultDepth);
}

TEST(DdsTopics, EveryKeyedTopicHoldsMoreThanTenInstancesConsistently) {
  for (Topic t : kTopics) {
    for (const auto& limits : {writer_qos(t).resource_limits(), reader_qos(t).resource_limits()}) {
      EXPECT_GT(limits.max_instances, 10) << topic_name(t);  // Fast DDS's default is 10
      EXPECT_GE(limits.max_samples, limits.max_instances * limits.max_samples_per_instance)
          << topic_name(t);
    }
  }
  EXPECT_GE(writer_qos(Topic::RobotState).resource_limits().max_instances, 1024);
}

TEST(DdsTopics, ParticipantRegistersEveryTypeUnderItsTopic) {
  Participant participant(test::loopback(0, "topics"));
  for (Topic t : kTopics) {
    EXPECT_EQ(participant.topic(t).get_name(), topic_name(t));
    EXPECT_EQ(participant.topic(t).get_type_name(), type_name(t));
    EXPECT_NE(participant.domain_participant().find_type(std::string(type_name(t))).get(), nullptr);
    // Fast DDS accepts the QoS as is: creation would throw otherwise.
    participant.create_writer(t);
    participant.create_reader(t);
  }
}

TEST(DdsTopics, ParticipantConstructionFailsLoudly) {
  auto options = test::loopback(0, "bad domain");
  options.domain_id = kMaxDomainId + 1;  // Fast DDS 2.9.1 itself would exit() the process
  try {
    Participant participant(options);
    ADD_FAILURE() << "a participant on domain " << options.domain_id;
  } catch (const DdsError& e) {
    EXPECT_STREQ(e.what(), "DDS domain 233 is outside [0, 232]");
  }
}

}  // namespace
}  // namespace termes::dds

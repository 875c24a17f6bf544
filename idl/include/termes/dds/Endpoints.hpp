#pragma once
#include <chrono>
#include <cstdint>
#include <vector>

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "termes/dds/Topics.hpp"
#include "termes/msg/ActionResultPubSubTypes.h"
#include "termes/msg/AssignmentPubSubTypes.h"
#include "termes/msg/BuildProgressPubSubTypes.h"
#include "termes/msg/RobotStatePubSubTypes.h"
#include "termes/msg/WorldStatePubSubTypes.h"

namespace termes::dds {

namespace wire = termes::msg::dds_;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;

/// The topic each generated type travels on.
template <class Msg>
struct TopicOf;
template <>
struct TopicOf<wire::RobotState_> {
  static constexpr Topic value = Topic::RobotState;
};
template <>
struct TopicOf<wire::Assignment_> {
  static constexpr Topic value = Topic::Assignment;
};
template <>
struct TopicOf<wire::ActionResult_> {
  static constexpr Topic value = Topic::ActionResult;
};
template <>
struct TopicOf<wire::WorldState_> {
  static constexpr Topic value = Topic::WorldState;
};
template <>
struct TopicOf<wire::BuildProgress_> {
  static constexpr Topic value = Topic::BuildProgress;
};

/// A typed handle on a DataWriter that a Participant owns: valid as long as
/// the participant is.
template <class Msg>
class Writer {
 public:
  explicit Writer(fdds::DataWriter& writer) : writer_(&writer) {}

  /// Publishes `sample` (the instance is its key). False if Fast DDS refused.
  bool write(const Msg& sample) { return writer_->write(const_cast<Msg*>(&sample)); }
  /// Tells readers the instance keyed like `sample` is gone (a robot left).
  bool dispose(const Msg& sample) {
    return writer_->dispose(const_cast<Msg*>(&sample), fdds::HANDLE_NIL) == ReturnCode::RETCODE_OK;
  }
  /// Readers currently matched.
  int32_t matched() const {
    fdds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  fdds::DataWriter& raw() const { return *writer_; }

 private:
  fdds::DataWriter* writer_;
};

/// A typed handle on a DataReader that a Participant owns: valid as long as
/// the participant is.
template <class Msg>
class Reader {
 public:
  explicit Reader(fdds::DataReader& reader) : reader_(&reader) {}

  /// Takes every sample waiting, in arrival order; skips disposals and
  /// other samples without data.
  std::vector<Msg> take() {
    std::vector<Msg> out;
    Msg sample;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data) out.push_back(sample);
    }
    return out;
  }
  /// One sample taken with its SampleInfo. `valid` is false for a change of
  /// instance state without data (disposed, or no writers alive); then only
  /// the key fields of `sample` are meaningful.
  struct Taken {
    Msg sample;
    fdds::SampleInfo info;
    bool valid() const { return info.valid_data; }
  };
  /// Takes every sample waiting, in arrival order, including the
  /// instance-state changes take() skips.
  std::vector<Taken> take_with_info() {
    std::vector<Taken> out;
    Taken t;
    while (reader_->take_next_sample(&t.sample, &t.info) == ReturnCode::RETCODE_OK) {
      out.push_back(t);
    }
    return out;
  }
  /// Blocks until a sample is unread or `timeout` passes; true if one is.
  bool wait(std::chrono::nanoseconds timeout) {
    const auto ns = timeout.count();
    return reader_->wait_for_unread_message(
        {static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)});
  }
  /// Writers currently matched.
  int32_t matched() const {
    fdds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  /// Liveliness of the matched writers (alive_count, not_alive_count, ...).
  fdds::LivelinessChangedStatus liveliness() const {
    fdds::LivelinessChangedStatus status;
    reader_->get_liveliness_changed_status(status);
    return status;
  }
  fdds::DataReader& raw() const { return *reader_; }

 private:
  fdds::DataReader* reader_;
};

}  // namespace termes::dds

#pragma once
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mutex>
#include <vector>

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "termes/dds/Topics.hpp"
#include "termes/msg/ActionResultPubSubTypes.h"
#include "termes/msg/AssignmentPubSubTypes.h"
#include "termes/msg/BuildProgressPubSubTypes.h"
#include "termes/msg/CoordinatorPresencePubSubTypes.h"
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
template <>
struct TopicOf<wire::CoordinatorPresence_> {
  static constexpr Topic value = Topic::CoordinatorPresence;
};

/// On a secure fleet, the robots each remote writer of robot state and
/// results may speak for: the robots whose partitions (robot_partition() in
/// Participant.hpp) it publishes in. Access control lets a writer into a
/// robot's partition only if its participant's signed permissions grant it,
/// so what this guard learns from discovery is backed by the CA; a Reader
/// with a guard then drops every sample whose robot_id the writer may not
/// speak for (an agent of robots 0..3 writing robot 5's state on its own,
/// legitimate writer). Thread-safe: discovery fills it from Fast DDS's
/// threads, readers ask from the node's.
class RobotWriterGuard {
 public:
  using Key = std::array<uint8_t, 16>;
  static Key key(const fdds::InstanceHandle_t& handle) {
    Key k{};
    const eprosima::fastrtps::rtps::octet* bytes = handle.value;
    std::copy(bytes, bytes + k.size(), k.begin());
    return k;
  }
  /// Writer `writer` was discovered (or changed) with the robot partitions
  /// `robots`.
  void discovered(const fdds::InstanceHandle_t& writer, std::vector<int32_t> robots) {
    std::lock_guard<std::mutex> lock(mutex_);
    writers_[key(writer)] = std::move(robots);
  }
  void removed(const fdds::InstanceHandle_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    writers_.erase(key(writer));
  }
  /// Whether `writer` may publish robot `robot`'s samples; counts (and logs
  /// the first few) refusals.
  bool allows(const fdds::InstanceHandle_t& writer, int32_t robot) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = writers_.find(key(writer));
      if (it != writers_.end() &&
          std::find(it->second.begin(), it->second.end(), robot) != it->second.end())
        return true;
    }
    if (dropped_.fetch_add(1) < 10) {
      std::fprintf(stderr,
                   "termes: dropped a sample for robot %d from a writer not in that robot's "
                   "partition\n",
                   robot);
    }
    return false;
  }
  /// Samples dropped so far.
  uint64_t dropped() const { return dropped_.load(); }

 private:
  std::mutex mutex_;
  std::map<Key, std::vector<int32_t>> writers_;
  std::atomic<uint64_t> dropped_{0};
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
  /// `guard`, if any (a secure fleet's robot-state and result readers),
  /// must outlive the reader; samples it refuses are never returned.
  explicit Reader(fdds::DataReader& reader, RobotWriterGuard* guard = nullptr)
      : reader_(&reader), guard_(guard) {}

  /// Takes every sample waiting, in arrival order; skips disposals and
  /// other samples without data.
  std::vector<Msg> take() {
    std::vector<Msg> out;
    Msg sample;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode::RETCODE_OK) {
      if (info.valid_data && admitted(sample, info)) out.push_back(sample);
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
      if (admitted(t.sample, t.info)) out.push_back(t);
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
  bool admitted(const Msg& sample, const fdds::SampleInfo& info) {
    if constexpr (requires { sample.robot_id(); }) {
      // An instance-state change Fast DDS makes itself (no writers left)
      // names no writer, and no peer can forge one.
      if (!info.valid_data && !info.publication_handle.isDefined()) return true;
      if (guard_ != nullptr) return guard_->allows(info.publication_handle, sample.robot_id());
    }
    return true;
  }

  fdds::DataReader* reader_;
  RobotWriterGuard* guard_ = nullptr;
};

}  // namespace termes::dds

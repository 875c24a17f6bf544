#pragma once
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "termes/dds/Participant.hpp"

/// What every fleet node (termes world, coordinator, agent) shares: the stop
/// flag that SIGINT and SIGTERM raise, a bound on the run time, the
/// --domain/--profile options, and a listener that wakes the node's loop
/// and queues the liveliness and match changes Fast DDS reports.
namespace termes::dds {

/// Installs SIGINT and SIGTERM handlers that raise the process's stop flag
/// (after Fast DDS's hello_world example: the loop polls it, nothing is
/// torn down inside a signal handler).
void install_stop_handlers();
/// The stop flag: raised by a signal or by request_stop().
bool stop_requested();
void request_stop();

/// Nanoseconds since the epoch, on the system clock (for logs and stamps).
int64_t wall_ns();
/// Seconds since the epoch, as a double, for log lines.
double wall_seconds();

/// Settings every node takes from the command line.
struct NodeOptions {
  uint32_t domain = 0;
  /// "default" (shared memory plus UDPv4, multicast discovery), "loopback"
  /// (UDPv4 on 127.0.0.1 only), or the path of a Fast DDS XML file whose
  /// participant profile "termes_participant" is used (see deploy/).
  std::string profile = "default";
  /// Stop after this many seconds (0: run until stopped), so that tests and
  /// scripts always end.
  double max_seconds = 0;
  /// DDS partition; empty = the default partition.
  std::string partition;
  /// DDS Security: a folder written by deploy/security/make-certs.sh, whose
  /// `identity` subfolder holds this node's certificate, key and
  /// permissions. Empty: no security.
  std::string security_dir;
  /// world, coordinator, observer, or agent-F-L (agent_identity()).
  std::string identity;
  /// The robots this node speaks for (an agent's), see
  /// ParticipantOptions::robots.
  std::vector<int32_t> robots;
};

/// The participant options `options` describe, named `name`. Throws
/// DdsError for an unknown profile, and InputError (exit status 2) naming
/// the file when a DDS Security file of security_dir/identity is missing
/// or unreadable.
ParticipantOptions participant_options(const NodeOptions& options, const std::string& name);

/// The run-time bound of NodeOptions::max_seconds.
class RunBound {
 public:
  explicit RunBound(double max_seconds);
  bool expired() const;
  double elapsed_seconds() const;

 private:
  std::chrono::steady_clock::time_point start_;
  double max_seconds_;
};

/// A node loop's alarm clock: listeners ring it, the loop sleeps on it.
class Wakeup {
 public:
  void notify();
  /// Returns when notified (since the last wait) or after `timeout`.
  void wait_for(std::chrono::milliseconds timeout);

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool rung_ = false;
};

/// A writer's identity, as a map key: the bytes of its instance handle
/// (its GUID).
using WriterKey = std::array<uint8_t, 16>;
WriterKey writer_key(const fdds::InstanceHandle_t& handle);

/// A reader listener that rings a Wakeup on every sample and queues the
/// writers whose liveliness changed or that stopped matching, for the
/// node's loop to handle in its own thread.
class ReaderEvents : public fdds::DataReaderListener {
 public:
  struct Liveliness {
    WriterKey writer;
    bool alive;  ///< false: the writer lost its liveliness or went away
  };
  explicit ReaderEvents(Wakeup& wakeup) : wakeup_(wakeup) {}

  void on_data_available(fdds::DataReader* reader) override;
  void on_liveliness_changed(fdds::DataReader* reader,
                             const fdds::LivelinessChangedStatus& status) override;
  void on_subscription_matched(fdds::DataReader* reader,
                               const fdds::SubscriptionMatchedStatus& status) override;

  /// The liveliness changes since the last call, oldest first.
  std::vector<Liveliness> take_liveliness();
  /// Writers unmatched since the last call.
  std::vector<WriterKey> take_unmatched();

 private:
  Wakeup& wakeup_;
  std::mutex mutex_;
  std::vector<Liveliness> liveliness_;
  std::vector<WriterKey> unmatched_;
};

}  // namespace termes::dds

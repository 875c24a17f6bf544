#include "termes/dds/Node.hpp"

#include <atomic>
#include <csignal>
#include <cstring>

#include <fmt/format.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>

#include "termes/core/InputError.hpp"

namespace termes::dds {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true); }

}  // namespace

void install_stop_handlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() { return g_stop.load(); }
void request_stop() { g_stop.store(true); }

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double wall_seconds() { return static_cast<double>(wall_ns()) * 1e-9; }

ParticipantOptions participant_options(const NodeOptions& options, const std::string& name) {
  ParticipantOptions p;
  p.domain_id = options.domain;
  p.name = name;
  p.partition = options.partition;
  p.robots = options.robots;
  if (!options.security_dir.empty()) {
    if (options.identity.empty()) throw DdsError("--security-dir needs an identity to use");
    p.security = security_files_in(options.security_dir, options.identity);
    if (const std::string bad = unreadable_security_file(*p.security); !bad.empty()) {
      const auto colon = bad.rfind(": ");
      if (colon == std::string::npos) throw InputError(options.security_dir, bad);
      throw InputError(bad.substr(0, colon),
                       fmt::format("cannot read this DDS Security file of identity \"{}\" ({}); "
                                   "deploy/security/make-certs.sh writes them",
                                   options.identity, bad.substr(colon + 2)));
    }
  }
  if (options.profile == "default") {
    p.transport = TransportProfile::Default;
  } else if (options.profile == "loopback") {
    p.transport = TransportProfile::Loopback;
  } else if (options.profile.size() > 4 &&
             options.profile.compare(options.profile.size() - 4, 4, ".xml") == 0) {
    p.transport = TransportProfile::Xml;
    p.xml_file = options.profile;
  } else {
    throw DdsError(fmt::format(
        "unknown profile \"{}\"; choose default, loopback or a Fast DDS XML file (*.xml)",
        options.profile));
  }
  return p;
}

RunBound::RunBound(double max_seconds)
    : start_(std::chrono::steady_clock::now()), max_seconds_(max_seconds) {}

double RunBound::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool RunBound::expired() const { return max_seconds_ > 0 && elapsed_seconds() >= max_seconds_; }

void Wakeup::notify() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rung_ = true;
  }
  cv_.notify_all();
}

void Wakeup::wait_for(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return rung_; });
  rung_ = false;
}

WriterKey writer_key(const fdds::InstanceHandle_t& handle) {
  WriterKey key{};
  const eprosima::fastrtps::rtps::octet* bytes = handle.value;
  std::memcpy(key.data(), bytes, key.size());
  return key;
}

void ReaderEvents::on_data_available(fdds::DataReader*) { wakeup_.notify(); }

void ReaderEvents::on_liveliness_changed(fdds::DataReader*,
                                         const fdds::LivelinessChangedStatus& status) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const WriterKey writer = writer_key(status.last_publication_handle);
    if (status.alive_count_change > 0) liveliness_.push_back({writer, true});
    if (status.alive_count_change < 0 || status.not_alive_count_change > 0)
      liveliness_.push_back({writer, false});
  }
  wakeup_.notify();
}

void ReaderEvents::on_subscription_matched(fdds::DataReader*,
                                           const fdds::SubscriptionMatchedStatus& status) {
  if (status.current_count_change < 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    unmatched_.push_back(writer_key(status.last_publication_handle));
  }
  wakeup_.notify();
}

std::vector<ReaderEvents::Liveliness> ReaderEvents::take_liveliness() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(liveliness_, {});
}

std::vector<WriterKey> ReaderEvents::take_unmatched() {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(unmatched_, {});
}

}  // namespace termes::dds

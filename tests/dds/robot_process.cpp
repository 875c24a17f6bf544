// A stand-in robot for the liveliness tests: one loopback participant that
// publishes one robot's state every 100 ms until it is killed, stopped with
// SIGINT/SIGTERM, or its time is up (so a test that dies cannot leave it
// running).
//
//   termes_dds_robot DOMAIN PARTITION ROBOT LEASE_MS MAX_SECONDS
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>

#include "termes/dds/Convert.hpp"
#include "termes/dds/Participant.hpp"

namespace {

std::atomic<bool> stop{false};

void on_signal(int) { stop = true; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s DOMAIN PARTITION ROBOT LEASE_MS MAX_SECONDS\n", argv[0]);
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    termes::dds::route_fastdds_log_to_stderr();
    termes::dds::ParticipantOptions options;
    options.domain_id = static_cast<uint32_t>(std::stoul(argv[1]));
    options.transport = termes::dds::TransportProfile::Loopback;
    options.partition = argv[2];
    options.name = "termes_dds_robot";
    options.lease = std::chrono::milliseconds(std::stol(argv[4]));
    const int32_t robot = std::stoi(argv[3]);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(std::stol(argv[5]));

    termes::dds::Participant participant(options);
    auto writer = participant.writer<termes::msg::dds_::RobotState_>();
    const termes::Grid grid{4, 4};
    termes::dds::RobotStatus status;
    status.robot = robot;
    while (!stop && std::chrono::steady_clock::now() < end) {
      status.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
      writer.write(termes::dds::to_wire(status, grid));
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "termes_dds_robot: %s\n", e.what());
    return 1;
  }
  return 0;
}

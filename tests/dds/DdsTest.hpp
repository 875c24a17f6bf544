#pragma once
// Shared set-up of the DDS tests: loopback participants on a domain of the
// test's own, and polling with a deadline (no fixed sleeps).
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <thread>

#include <unistd.h>

#include "termes/dds/Participant.hpp"

namespace termes::dds::test {

/// The domain of the test with offset `offset`: TERMES_DDS_TEST_DOMAIN_BASE
/// (default 60) plus the offset. Each test names a different offset.
inline uint32_t test_domain(uint32_t offset) {
  uint32_t base = 60;
  if (const char* env = std::getenv("TERMES_DDS_TEST_DOMAIN_BASE")) {
    base = static_cast<uint32_t>(std::strtoul(env, nullptr, 10));
  }
  return base + offset;
}

/// This process's partition: peers of another test process never match.
inline std::string test_partition() { return "termes-test-" + std::to_string(::getpid()); }

inline ParticipantOptions loopback(uint32_t domain_offset, const std::string& name) {
  ParticipantOptions options;
  options.domain_id = test_domain(domain_offset);
  options.transport = TransportProfile::Loopback;
  options.name = name;
  options.partition = test_partition();
  return options;
}

/// Polls `done` every 10 ms until it holds or `timeout` passes; returns its
/// last value.
template <class F>
bool eventually(F&& done, std::chrono::milliseconds timeout = std::chrono::seconds(15)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace termes::dds::test

#pragma once
#include <chrono>
#include <cstdint>

#include <fastdds/rtps/common/Time_t.h>

namespace termes::dds {

/// A Fast DDS duration from a std::chrono one (non-negative, below 2^31 s).
inline eprosima::fastrtps::Duration_t to_duration(std::chrono::nanoseconds d) {
  const auto ns = d.count();
  return {static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

}  // namespace termes::dds

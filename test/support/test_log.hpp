#pragma once
// Writing LCM messages into a log file, for tests that replay or read logs.
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <vector>

namespace rgbd::test {

/// Encodes `msg` and appends it to `log` on `channel` with event time `utime`; false on failure.
template <class T>
bool appendToLog(lcm::LogFile& log, const std::string& channel, const T& msg, int64_t utime, int64_t eventnum = 0) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev;
  ev.eventnum = eventnum;
  ev.timestamp = utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  return log.writeEvent(&ev) == 0;
}

}  // namespace rgbd::test

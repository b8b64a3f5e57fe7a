#pragma once
// What rgbd-monitor measures, as plain code: per channel, how many messages
// came, how big, how fast, which were rejected and why; per module, its last
// heartbeat. Messages are classified by their LCM fingerprint, so the monitor
// needs no list of channels.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "rgbd/status_t.hpp"

namespace rgbd::monitor {

struct ChannelStats {
  std::string type;  ///< "rgbd.frame_t", or "unknown" for a fingerprint of no project type
  int64_t received = 0;
  int64_t rejected = 0;
  std::map<std::string, int64_t> reasons;  ///< rejection reason -> count (at most kMaxReasons)
  int64_t bytes = 0;
  int64_t first_utime = 0, last_utime = 0;  ///< receive times, microseconds
  int64_t seq_first = -1, seq_last = -1, seq_gaps = 0;
};

class ChannelMonitor {
 public:
  static constexpr size_t kMaxReasons = 20;

  /// Classifies, decodes and validates one message received at `recv_utime`.
  void add(const std::string& channel, const void* data, size_t size, int64_t recv_utime);

  const std::map<std::string, ChannelStats>& channels() const { return channels_; }
  const std::map<std::string, status_t>& modules() const { return modules_; }
  int64_t totalRejected() const;

  /// A fixed-width table of the channels, and one line per module heartbeat.
  std::string table() const;
  static std::string statusLine(const status_t& s);
  nlohmann::json summary() const;

 private:
  void noteSeq(ChannelStats& c, int64_t seq);
  std::map<std::string, ChannelStats> channels_;
  std::map<std::string, status_t> modules_;  ///< by "module@host"
};

}  // namespace rgbd::monitor

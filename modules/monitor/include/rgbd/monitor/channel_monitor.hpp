#pragma once
// What rgbd-monitor measures, as plain code: per channel, how many messages
// came, how big, how fast, which were rejected and why; per module, its last
// heartbeat. Messages are classified by their LCM fingerprint, so the monitor
// needs no list of channels.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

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
  /// Per valid data message, its age at receipt: receive time - the utime it carries (the
  /// capture time of its source frame), microseconds; the first kMaxAges are kept.
  std::vector<int64_t> ages_us;
  /// How many of them came in the channel's first kWarmupUs (start-up: models loading, caches cold).
  size_t warmup_ages = 0;
};

/// The p-th percentile (0-100, nearest rank) of `values` (copied); 0 when empty.
int64_t percentile(std::vector<int64_t> values, double p);

class ChannelMonitor {
 public:
  static constexpr size_t kMaxReasons = 20;
  static constexpr size_t kMaxAges = 1 << 20;  ///< ~10 hours of one channel at 30 Hz
  static constexpr int64_t kWarmupUs = 2'000'000;

  /// Classifies, decodes and validates one message received at `recv_utime`.
  void add(const std::string& channel, const void* data, size_t size, int64_t recv_utime);

  const std::map<std::string, ChannelStats>& channels() const { return channels_; }
  const std::map<std::string, status_t>& modules() const { return modules_; }
  int64_t totalRejected() const;

  /// A fixed-width table of the channels, and one line per module heartbeat.
  std::string table() const;
  static std::string statusLine(const status_t& s);
  /// Per channel its counts, rate, sequence gaps and, for data messages, `age_ms`: the p50, p95,
  /// p99 and max of their age at receipt (same-host clocks) after the channel's first kWarmupUs,
  /// and `age_ms_all` the same over every message; per module its last heartbeat.
  nlohmann::json summary() const;

 private:
  void noteSeq(ChannelStats& c, int64_t seq);
  std::map<std::string, ChannelStats> channels_;
  std::map<std::string, status_t> modules_;  ///< by "module@host"
};

}  // namespace rgbd::monitor

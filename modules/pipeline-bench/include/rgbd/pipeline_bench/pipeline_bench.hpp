#pragma once
// What rgbd-bench measures, as plain code: when each frame's messages passed
// each stage, and what each process cost.
#include <sys/types.h>

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rgbd::bench {

/// p50/p95/p99 etc. of a sample (milliseconds); empty input gives NaNs.
struct Percentiles {
  double p50, p95, p99, max, mean;
  size_t n;
};
Percentiles percentiles(std::vector<double> values);

/// Receive times of the messages of each frame on each stage's channel.
class StageTimes {
 public:
  /// `stages`: channels in pipeline order, the first being the frames.
  explicit StageTimes(std::vector<std::string> stages) : stages_(std::move(stages)) {}

  /// A message of frame `seq` with capture time `capture_utime` arrived on `channel` at `recv_utime`.
  void add(const std::string& channel, int64_t seq, int64_t capture_utime, int64_t recv_utime);

  /// Only frames whose first stage arrived in [from, to) count (microseconds).
  nlohmann::json summary(int64_t from_utime, int64_t to_utime) const;

 private:
  struct Frame {
    int64_t capture_utime = 0;
    std::map<std::string, int64_t> recv;
  };
  std::vector<std::string> stages_;
  std::map<int64_t, Frame> frames_;
};

/// CPU time and resident memory of a process, from /proc.
struct ProcessSample {
  double cpu_seconds = 0;  ///< user + system
  double rss_mb = 0;
  bool ok = false;
};
ProcessSample sampleProcess(pid_t pid);

/// Reads a peeked (seq, utime) from an encoded rgbd message whose first fields are
/// utime then seq (frame, cloud, segments, detections); false when too short.
bool peekStamp(const void* data, size_t size, int64_t& utime, int64_t& seq);

/// A Markdown table of rgbd-bench's JSON runs, one row per run.
std::string markdownTable(const nlohmann::json& runs);

/// The runs side by side, one column per run (fast and paper, 30 Hz and flat
/// out) and one row per measure: rates, drops, end-to-end and per-stage
/// p50/p95/p99, and per process CPU %, CPU ms per message it published, RSS.
std::string sideBySideTable(const nlohmann::json& runs);

/// CPU milliseconds per message published: `cpu_seconds` over `published`
/// messages (NaN when none was published).
double cpuMsPerMessage(double cpu_seconds, int64_t published);

/// The 1-minute load average of the machine (/proc/loadavg), NaN when unreadable.
double loadAverage1();

}  // namespace rgbd::bench

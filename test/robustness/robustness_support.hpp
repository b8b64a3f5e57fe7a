#pragma once
// Helpers of the robustness tests: they run the real module processes of
// binDir() over real udpm inside private network namespaces, record what
// crosses the wire with lcm-logger, and read that log back here.
#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/status_t.hpp"
#include "test_support.hpp"

namespace rgbd::robustness {

/// The project's default URL: loopback multicast, 4 MiB receive buffer.
inline const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

inline std::string bin(const std::string& program) { return test::binDir() + "/" + program; }

/// One message as lcm-logger wrote it: its receive time (µs since the epoch) and channel.
template <class T>
struct Timed {
  int64_t t = 0;
  std::string channel;
  T msg;
};

/// Every message of type T on channels matching `channels` (a regex), in log order;
/// messages that do not decode and validate are left out.
template <class T>
std::vector<Timed<T>> readLog(const std::string& path, const std::string& channels) {
  std::vector<Timed<T>> out;
  lcm::LogFile log(path, "r");
  if (!log.good()) return out;
  const std::regex re(channels);
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent()) {
    if (!std::regex_match(e->channel, re)) continue;
    Timed<T> m;
    m.t = e->timestamp;
    m.channel = e->channel;
    if (decodeAndValidate(e->data, static_cast<size_t>(e->datalen), m.msg).empty()) out.push_back(std::move(m));
  }
  return out;
}

inline std::vector<Timed<status_t>> readStatuses(const std::string& log) {
  return readLog<status_t>(log, "RGBD_STATUS");
}
inline std::vector<Timed<detection_list_t>> readDetections(const std::string& log) {
  return readLog<detection_list_t>(log, "RGBD_DETECTIONS");
}

/// The last heartbeat of each module (by name).
inline std::map<std::string, status_t> lastStatus(const std::vector<Timed<status_t>>& statuses) {
  std::map<std::string, status_t> last;
  for (const auto& s : statuses) last[s.msg.module] = s.msg;
  return last;
}

/// Mean output rate of `module` over the heartbeats received in [from, to) (µs); -1 when none.
inline double meanOutputHz(const std::vector<Timed<status_t>>& statuses, const std::string& module, int64_t from,
                           int64_t to) {
  double sum = 0;
  int n = 0;
  for (const auto& s : statuses)
    if (s.msg.module == module && s.t >= from && s.t < to && s.msg.state != status_t::STATE_STOPPING) {
      sum += s.msg.output_hz;
      ++n;
    }
  return n ? sum / n : -1.0;
}

/// Detection lists by frame seq (the last one of a seq wins).
inline std::map<int64_t, detection_list_t> bySeq(const std::vector<Timed<detection_list_t>>& lists) {
  std::map<int64_t, detection_list_t> out;
  for (const auto& d : lists) out[d.msg.seq] = d.msg;
  return out;
}

/// Equal, or both NaN (image-only detections have a NaN centroid).
inline bool sameFloat(float a, float b) { return a == b || (a != a && b != b); }

/// Why two detection lists of the same frame differ ("" when equal in every field).
inline std::string difference(const detection_list_t& a, const detection_list_t& b) {
  if (a.seq != b.seq || a.utime != b.utime) return "seq/utime differ";
  if (a.num_detections != b.num_detections)
    return std::to_string(a.num_detections) + " vs " + std::to_string(b.num_detections) + " detections";
  if (a.best != b.best) return "best " + std::to_string(a.best) + " vs " + std::to_string(b.best);
  for (int i = 0; i < a.num_detections; ++i) {
    const detection_t &x = a.detections[i], &y = b.detections[i];
    if (x.segment_id != y.segment_id || x.method != y.method || x.score != y.score || x.raw_score != y.raw_score ||
        x.weight != y.weight || x.box_x != y.box_x || x.box_y != y.box_y || x.box_width != y.box_width ||
        x.box_height != y.box_height || x.template_index != y.template_index || x.template_scale != y.template_scale || x.center_u != y.center_u ||
        x.center_v != y.center_v || !sameFloat(x.centroid[0], y.centroid[0]) || !sameFloat(x.centroid[1], y.centroid[1]) ||
        !sameFloat(x.centroid[2], y.centroid[2]))
      return "detection " + std::to_string(i) + " differs (score " + std::to_string(x.score) + " vs " +
             std::to_string(y.score) + ")";
  }
  return "";
}

/// The value of "key=value" in a script's output (the last such line), or "" when absent.
inline std::string valueOf(const std::string& output, const std::string& key) {
  std::string value;
  size_t pos = 0;
  const std::string needle = key + "=";
  while ((pos = output.find(needle, pos)) != std::string::npos) {
    if (pos == 0 || output[pos - 1] == '\n' || output[pos - 1] == ' ') {
      const size_t start = pos + needle.size();
      const size_t end = output.find_first_of(" \n", start);
      value = output.substr(start, end == std::string::npos ? std::string::npos : end - start);
    }
    pos += needle.size();
  }
  return value;
}

inline int64_t int64Of(const std::string& output, const std::string& key) {
  const std::string v = valueOf(output, key);
  return v.empty() ? -1 : std::stoll(v);
}

/// A shell snippet that waits (at most 20 s) until lcm-logger's `log` holds a heartbeat
/// of each module: they have started and subscribed (a node subscribes before its
/// first heartbeat), however long a loaded machine took to start them.
inline std::string waitForHeartbeats(const std::string& log, const std::vector<std::string>& modules) {
  std::string all;
  for (const std::string& m : modules) all += " && grep -q -a '" + m + "' " + log;
  return "i=0; while [ $i -lt 200 ]; do [ -s " + log + " ]" + all + " && break; sleep 0.1; i=$((i+1)); done\n";
}

/// A shell snippet that prints "NAME=<VmRSS kB>" for process PIDVAR (a shell variable name).
inline std::string printRss(const std::string& name, const std::string& pid_var) {
  return "echo " + name + "=$(awk '/^VmRSS:/{print $2}' /proc/$" + pid_var + "/status)\n";
}

}  // namespace rgbd::robustness

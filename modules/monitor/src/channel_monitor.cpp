#include "rgbd/monitor/channel_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rgbd/message_validation.hpp"

namespace rgbd::monitor {
namespace {

int64_t fingerprint(const void* data, size_t size) {
  if (size < 8) return 0;
  const auto* b = static_cast<const uint8_t*>(data);
  uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | b[i];
  return static_cast<int64_t>(h);
}

}  // namespace

int64_t percentile(std::vector<int64_t> values, double p) {
  if (values.empty()) return 0;
  const size_t rank = static_cast<size_t>(std::ceil(std::clamp(p, 0.0, 100.0) / 100.0 * values.size()));
  const size_t k = rank == 0 ? 0 : rank - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

void ChannelMonitor::noteSeq(ChannelStats& c, int64_t seq) {
  if (c.seq_first < 0) c.seq_first = seq;
  if (c.seq_last >= 0 && seq > c.seq_last + 1) c.seq_gaps += seq - c.seq_last - 1;
  c.seq_last = seq;
}

void ChannelMonitor::add(const std::string& channel, const void* data, size_t size, int64_t recv_utime) {
  ChannelStats& c = channels_[channel];
  ++c.received;
  c.bytes += static_cast<int64_t>(size);
  if (c.first_utime == 0) c.first_utime = recv_utime;
  c.last_utime = recv_utime;

  std::string reason;
  const int64_t h = fingerprint(data, size);
  auto check = [&](auto msg, const char* name) {
    c.type = name;
    reason = decodeAndValidate(data, size, msg);
    if (!reason.empty()) return;
    if constexpr (std::is_same_v<decltype(msg), status_t>) {
      modules_[msg.module + "@" + msg.host] = msg;
    } else {
      noteSeq(c, msg.seq);
      if (msg.utime > 0 && c.ages_us.size() < kMaxAges) {
        c.ages_us.push_back(recv_utime - msg.utime);
        if (recv_utime - c.first_utime < kWarmupUs) c.warmup_ages = c.ages_us.size();
      }
    }
  };
  if (h == frame_t::getHash()) check(frame_t{}, "rgbd.frame_t");
  else if (h == point_cloud_t::getHash()) check(point_cloud_t{}, "rgbd.point_cloud_t");
  else if (h == segment_list_t::getHash()) check(segment_list_t{}, "rgbd.segment_list_t");
  else if (h == detection_list_t::getHash()) check(detection_list_t{}, "rgbd.detection_list_t");
  else if (h == status_t::getHash()) check(status_t{}, "rgbd.status_t");
  else {
    if (c.type.empty()) c.type = "unknown";
    reason = size < 8 ? "shorter than an LCM fingerprint" : "fingerprint of no rgbd type";
  }
  if (!reason.empty()) {
    ++c.rejected;
    if (c.reasons.size() < kMaxReasons || c.reasons.count(reason)) ++c.reasons[reason];
  }
}

int64_t ChannelMonitor::totalRejected() const {
  int64_t n = 0;
  for (const auto& [_, c] : channels_) n += c.rejected;
  return n;
}

std::string ChannelMonitor::statusLine(const status_t& s) {
  static const char* states[] = {"ok", "waiting", "degraded", "stopping"};
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%-14s %-10s pid %-7d %-8s in %5.1f Hz  out %5.1f Hz  latency %6.1f ms (max %6.1f)  age %7.1f ms  "
                "dropped %lld  rejected %lld%s%s",
                s.module.c_str(), s.host.c_str(), s.pid, (s.state >= 0 && s.state <= 3) ? states[s.state] : "?",
                s.input_hz, s.output_hz, s.latency_ms, s.latency_max_ms, s.age_ms, static_cast<long long>(s.dropped),
                static_cast<long long>(s.rejected), s.last_error.empty() ? "" : "  last: ", s.last_error.c_str());
  return buf;
}

std::string ChannelMonitor::table() const {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%-18s %-22s %8s %8s %12s %8s %9s\n", "channel", "type", "msgs", "Hz", "bytes/msg",
                "gaps", "rejected");
  out += buf;
  for (const auto& [name, c] : channels_) {
    const double span = (c.last_utime - c.first_utime) / 1e6;
    const double hz = (c.received > 1 && span > 0) ? (c.received - 1) / span : 0.0;
    std::snprintf(buf, sizeof(buf), "%-18s %-22s %8lld %8.1f %12.0f %8lld %9lld\n", name.c_str(), c.type.c_str(),
                  static_cast<long long>(c.received), hz, c.received ? double(c.bytes) / c.received : 0.0,
                  static_cast<long long>(c.seq_gaps), static_cast<long long>(c.rejected));
    out += buf;
  }
  for (const auto& [_, s] : modules_) out += statusLine(s) + "\n";
  return out;
}

nlohmann::json ChannelMonitor::summary() const {
  nlohmann::json j;
  j["channels"] = nlohmann::json::object();
  for (const auto& [name, c] : channels_) {
    const double span = (c.last_utime - c.first_utime) / 1e6;
    j["channels"][name] = {{"type", c.type},
                           {"received", c.received},
                           {"rejected", c.rejected},
                           {"reasons", c.reasons},
                           {"bytes", c.bytes},
                           {"mean_bytes", c.received ? double(c.bytes) / c.received : 0.0},
                           {"rate_hz", (c.received > 1 && span > 0) ? (c.received - 1) / span : 0.0},
                           {"seq_first", c.seq_first},
                           {"seq_last", c.seq_last},
                           {"seq_gaps", c.seq_gaps}};
    auto ages = [](const std::vector<int64_t>& a) {
      return nlohmann::json{{"p50", percentile(a, 50) / 1e3}, {"p95", percentile(a, 95) / 1e3},
                            {"p99", percentile(a, 99) / 1e3}, {"max", *std::max_element(a.begin(), a.end()) / 1e3},
                            {"messages", a.size()}};
    };
    if (!c.ages_us.empty()) j["channels"][name]["age_ms_all"] = ages(c.ages_us);
    if (c.ages_us.size() > c.warmup_ages)
      j["channels"][name]["age_ms"] =
          ages(std::vector<int64_t>(c.ages_us.begin() + static_cast<std::ptrdiff_t>(c.warmup_ages), c.ages_us.end()));
  }
  j["modules"] = nlohmann::json::object();
  for (const auto& [key, s] : modules_)
    j["modules"][key] = {{"module", s.module}, {"host", s.host}, {"pid", s.pid}, {"state", s.state},
                         {"input_hz", s.input_hz}, {"output_hz", s.output_hz}, {"latency_ms", s.latency_ms},
                         {"age_ms", s.age_ms}, {"received", s.received}, {"published", s.published},
                         {"dropped", s.dropped}, {"rejected", s.rejected}, {"last_error", s.last_error}};
  return j;
}

}  // namespace rgbd::monitor

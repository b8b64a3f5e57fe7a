#include "rgbd/pipeline_bench/pipeline_bench.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

namespace rgbd::bench {

Percentiles percentiles(std::vector<double> v) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return {nan, nan, nan, nan, nan, 0};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0))]; };
  double sum = 0;
  for (double x : v) sum += x;
  return {at(0.50), at(0.95), at(0.99), v.back(), sum / v.size(), v.size()};
}

void StageTimes::add(const std::string& channel, int64_t seq, int64_t capture_utime, int64_t recv_utime) {
  Frame& f = frames_[seq];
  if (channel == stages_.front()) f.capture_utime = capture_utime;
  f.recv.emplace(channel, recv_utime);  // the first arrival counts
}

namespace {

nlohmann::json toJson(const Percentiles& p) {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(std::round(x * 100) / 100) : nlohmann::json(nullptr); };
  return {{"p50_ms", num(p.p50)}, {"p95_ms", num(p.p95)}, {"p99_ms", num(p.p99)}, {"max_ms", num(p.max)},
          {"mean_ms", num(p.mean)}, {"n", p.n}};
}

}  // namespace

nlohmann::json StageTimes::summary(int64_t from, int64_t to) const {
  std::map<std::string, std::vector<double>> stage_ms;
  std::vector<double> end_to_end;
  std::map<std::string, int64_t> reached;
  int64_t frames = 0;
  for (const auto& [seq, f] : frames_) {
    auto first = f.recv.find(stages_.front());
    if (first == f.recv.end() || first->second < from || first->second >= to) continue;
    ++frames;
    for (size_t i = 0; i < stages_.size(); ++i) {
      auto it = f.recv.find(stages_[i]);
      if (it == f.recv.end()) continue;
      ++reached[stages_[i]];
      if (i > 0) {
        auto prev = f.recv.find(stages_[i - 1]);
        if (prev != f.recv.end()) stage_ms[stages_[i - 1] + " -> " + stages_[i]].push_back((it->second - prev->second) / 1000.0);
      }
    }
    auto last = f.recv.find(stages_.back());
    if (last != f.recv.end() && f.capture_utime > 0) end_to_end.push_back((last->second - f.capture_utime) / 1000.0);
  }
  const double seconds = (to - from) / 1e6;
  nlohmann::json j;
  j["frames"] = frames;
  j["reached"] = reached;
  j["throughput_hz"] = seconds > 0 ? reached[stages_.back()] / seconds : 0.0;
  j["input_hz"] = seconds > 0 ? frames / seconds : 0.0;
  j["dropped"] = frames - reached[stages_.back()];
  j["drop_fraction"] = frames ? double(frames - reached[stages_.back()]) / frames : 0.0;
  j["stages"] = nlohmann::json::object();
  for (const auto& [name, v] : stage_ms) j["stages"][name] = toJson(percentiles(v));
  j["end_to_end"] = toJson(percentiles(end_to_end));
  return j;
}

ProcessSample sampleProcess(pid_t pid) {
  ProcessSample s;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return s;
  // Fields after the ")" that closes the command name: state is field 3, utime 14, stime 15.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return s;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  const double ticks = static_cast<double>(sysconf(_SC_CLK_TCK));
  s.cpu_seconds = (utime + stime) / ticks;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) s.rss_mb = std::stod(line.substr(6)) / 1024.0;
  s.ok = true;
  return s;
}

bool peekStamp(const void* data, size_t size, int64_t& utime, int64_t& seq) {
  if (size < 24) return false;
  const auto* b = static_cast<const uint8_t*>(data);
  auto read64 = [&](size_t off) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | b[off + i];
    return static_cast<int64_t>(v);
  };
  utime = read64(8);
  seq = read64(16);
  return true;
}

std::string markdownTable(const nlohmann::json& runs) {
  std::ostringstream out;
  out << "| mode | rate | input Hz | output Hz | dropped | end-to-end p50 / p95 / p99 ms | per stage p50 ms | CPU % (per process) | RSS MB max |\n";
  out << "|---|---|---|---|---|---|---|---|---|\n";
  auto fmt = [](const nlohmann::json& v) {
    if (v.is_null()) return std::string("-");
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.1f", v.get<double>());
    return std::string(buf);
  };
  for (const auto& r : runs) {
    const auto& s = r["result"];
    std::string stages, cpu, rss;
    for (const auto& [name, p] : s["stages"].items()) stages += (stages.empty() ? "" : "; ") + name + " " + fmt(p["p50_ms"]);
    for (const auto& [name, p] : r["processes"].items()) {
      cpu += (cpu.empty() ? "" : ", ") + name + " " + fmt(p["cpu_percent"]);
      rss += (rss.empty() ? "" : ", ") + name + " " + fmt(p["rss_mb_max"]);
    }
    const auto& e = s["end_to_end"];
    out << "| " << r["mode"].get<std::string>() << " | " << r["rate"].get<std::string>() << " | " << fmt(s["input_hz"])
        << " | " << fmt(s["throughput_hz"]) << " | " << s["dropped"].get<int64_t>() << " of " << s["frames"].get<int64_t>()
        << " | " << fmt(e["p50_ms"]) << " / " << fmt(e["p95_ms"]) << " / " << fmt(e["p99_ms"]) << " | " << stages << " | "
        << cpu << " | " << rss << " |\n";
  }
  return out.str();
}

double cpuMsPerMessage(double cpu_seconds, int64_t published) {
  return published > 0 ? cpu_seconds * 1000.0 / static_cast<double>(published) : std::numeric_limits<double>::quiet_NaN();
}

double loadAverage1() {
  std::ifstream in("/proc/loadavg");
  double load = std::numeric_limits<double>::quiet_NaN();
  in >> load;
  return load;
}

std::string sideBySideTable(const nlohmann::json& runs) {
  auto fmt = [](const nlohmann::json& v) {
    if (v.is_null() || !v.is_number() || !std::isfinite(v.get<double>())) return std::string("-");
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.1f", v.get<double>());
    return std::string(buf);
  };
  auto triple = [&](const nlohmann::json& p) {
    if (!p.is_object()) return std::string("-");
    return fmt(p["p50_ms"]) + " / " + fmt(p["p95_ms"]) + " / " + fmt(p["p99_ms"]);
  };
  // Rows in a stable order: the union of the stages and processes of all runs.
  std::vector<std::string> stages, processes;
  auto addUnique = [](std::vector<std::string>& v, const std::string& s) {
    if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
  };
  for (const auto& r : runs) {
    if (r.contains("stage_order"))
      for (const auto& st : r["stage_order"]) addUnique(stages, st.get<std::string>());
    for (const auto& [name, p] : r["result"]["stages"].items()) addUnique(stages, name);
    for (const auto& [name, p] : r["processes"].items()) addUnique(processes, name);
  }
  std::ostringstream out;
  out << "| measure |";
  for (const auto& r : runs) out << " " << r["mode"].get<std::string>() << ", " << r["rate"].get<std::string>() << " |";
  out << "\n|---|";
  for (size_t i = 0; i < runs.size(); ++i) out << "---|";
  out << "\n";
  auto row = [&](const std::string& name, const std::function<std::string(const nlohmann::json&)>& cell) {
    out << "| " << name << " |";
    for (const auto& r : runs) out << " " << cell(r) << " |";
    out << "\n";
  };
  row("load average (1 min) at start / end", [&](const nlohmann::json& r) {
    return fmt(r.value("load_start", nlohmann::json())) + " / " + fmt(r.value("load_end", nlohmann::json()));
  });
  row("input Hz (frames published)", [&](const nlohmann::json& r) { return fmt(r["result"]["input_hz"]); });
  row("output Hz (detections)", [&](const nlohmann::json& r) { return fmt(r["result"]["throughput_hz"]); });
  row("frames without detections", [&](const nlohmann::json& r) {
    return std::to_string(r["result"]["dropped"].get<int64_t>()) + " of " + std::to_string(r["result"]["frames"].get<int64_t>());
  });
  row("end to end p50 / p95 / p99 ms", [&](const nlohmann::json& r) { return triple(r["result"]["end_to_end"]); });
  for (const std::string& st : stages)
    row(st + " p50 / p95 / p99 ms", [&](const nlohmann::json& r) {
      return r["result"]["stages"].contains(st) ? triple(r["result"]["stages"][st]) : std::string("-");
    });
  auto proc = [&](const nlohmann::json& r, const std::string& name, const char* key) {
    return r["processes"].contains(name) ? fmt(r["processes"][name].value(key, nlohmann::json())) : std::string("-");
  };
  for (const std::string& p : processes) {
    row(p + " CPU %", [&](const nlohmann::json& r) { return proc(r, p, "cpu_percent"); });
    row(p + " CPU ms per message out", [&](const nlohmann::json& r) { return proc(r, p, "cpu_ms_per_message"); });
    row(p + " in process: algorithm / with messages ms", [&](const nlohmann::json& r) {
      if (!r["processes"].contains(p) || !r["processes"][p].contains("in_process")) return std::string("-");
      const nlohmann::json& c = r["processes"][p]["in_process"];
      return fmt(c.value("algorithm_ms", nlohmann::json())) + " / " + fmt(c.value("with_messages_ms", nlohmann::json()));
    });
    row(p + " RSS MB max", [&](const nlohmann::json& r) { return proc(r, p, "rss_mb_max"); });
  }
  return out.str();
}

}  // namespace rgbd::bench

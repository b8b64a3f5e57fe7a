// rgbd-launch: the main job. Starts the pipeline's modules as separate
// processes from config/pipeline.yaml, restarts one that dies, prints each
// module's status line, and stops them all on Ctrl-C / SIGTERM (or --duration).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "rgbd/config.hpp"
#include "rgbd/launcher/private_network.hpp"
#include "rgbd/launcher/supervisor.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/monitor/channel_monitor.hpp"

namespace fs = std::filesystem;
using namespace rgbd;

namespace {

struct StatusHandler {
  monitor::ChannelMonitor* monitor;
  void handle(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    monitor->add(channel, rbuf->data, rbuf->data_size, nowMicros());
  }
};

// The last non-empty line of a module's log: usually why it exited.
std::string lastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last = "(empty)";
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

std::string selfBinDir(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) return self.parent_path().string();
  return fs::path(argv0).parent_path().string();
}

struct LaunchOptions {
  std::string pipeline_file = configDir() + "/pipeline.yaml", private_network, log_dir, summary_file, lcm_url;
  std::string age_channel = "RGBD_DETECTIONS";
  double duration = 0, print_period = 1.0;
};

void addOptions(CLI::App& app, LaunchOptions& o) {
  app.add_option("pipeline", o.pipeline_file, "Pipeline file (YAML)")->capture_default_str();
  app.add_option("--duration", o.duration, "Stop after this many seconds (0 = until Ctrl-C/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--private-network", o.private_network,
                 "Run inside a private network namespace: auto (when no LCM URL is configured), yes, no")
      ->check(CLI::IsMember({"auto", "yes", "no"}));
  app.add_option("--lcm-url", o.lcm_url, "LCM URL for every module (overrides the pipeline file)");
  app.add_option("--log-dir", o.log_dir, "Folder of the modules' logs and the LCM log (overrides the pipeline file)");
  app.add_option("--print-period", o.print_period, "Seconds between status tables (0 = none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--summary", o.summary_file,
                 "Write the final statuses, restarts and the age channel's counts and age percentiles as JSON");
  app.add_option("--age-channel", o.age_channel,
                 "Also watch this channel: its messages' age at receipt (now - the capture time they carry), p50 / "
                 "p95 / p99 in the summary, after the channel's first 2 s and over all ('' = none)")
      ->capture_default_str();
}

/// Polls the modules and prints their status lines until Ctrl-C, --duration, or a required module
/// that keeps failing at start (then returns true).
bool supervise(LcmNode& node, launcher::Supervisor& supervisor, const monitor::ChannelMonitor& statuses,
               const LaunchOptions& o) {
  const int64_t start = nowMicros();
  int64_t next_print = start + static_cast<int64_t>(o.print_period * 1e6);
  while (node.ok()) {
    node.spinOnce(50);
    const int64_t now = nowMicros();
    for (const std::string& event : supervisor.poll(now)) std::cout << "rgbd-launch: " << event << std::endl;
    if (const launcher::ProcessState* p = supervisor.givenUpRequired()) {
      std::cerr << "rgbd-launch: " << p->spec.name << " keeps failing at start, stopping the pipeline; its log's last "
                << "line: " << lastLine(p->log_file) << "\n";
      return true;
    }
    if (o.duration > 0 && now - start >= o.duration * 1e6) break;
    if (o.print_period > 0 && now >= next_print) {
      std::cout << "--- " << (now - start) / 1000000 << " s" << std::endl;
      for (const auto& [_, s] : statuses.modules())
        if (s.module != "rgbd-launch" && s.module != "rgbd-monitor")
          std::cout << monitor::ChannelMonitor::statusLine(s) << std::endl;
      next_print = now + static_cast<int64_t>(o.print_period * 1e6);
    }
  }
  return false;
}

/// The age channel's line: messages, sequence range and gaps, age percentiles after the first 2 s.
void printAgeChannel(const nlohmann::json& summary, const std::string& age_channel) {
  if (age_channel.empty() || !summary["channels"].contains(age_channel)) return;
  const auto& c = summary["channels"][age_channel];
  std::cout << "  " << age_channel << ": " << c["received"] << " messages, seq " << c["seq_first"] << ".."
            << c["seq_last"] << " (" << c["seq_gaps"] << " missing)";
  if (c.contains("age_ms")) {
    char ages[128];
    std::snprintf(ages, sizeof ages, ", age at receipt after its first 2 s p50 / p95 / p99 %.1f / %.1f / %.1f ms",
                  c["age_ms"]["p50"].get<double>(), c["age_ms"]["p95"].get<double>(), c["age_ms"]["p99"].get<double>());
    std::cout << ages;
  }
  std::cout << std::endl;
}

/// Starts the modules, supervises them, stops them and reports; returns the exit code.
int launch(const launcher::PipelineConfig& config, const std::string& url, bool isolated, const LaunchOptions& o,
           const char* argv0) {
  NodeOptions node_options;
  node_options.module = "rgbd-launch";
  node_options.lcm_url = url;
  LcmNode node(node_options);
  monitor::ChannelMonitor statuses;
  StatusHandler handler{&statuses};
  node.lcm().subscribe(node_options.status_channel, &StatusHandler::handle, &handler);
  if (!o.age_channel.empty()) node.lcm().subscribe(o.age_channel, &StatusHandler::handle, &handler);

  launcher::Supervisor supervisor(config, fs::path(o.pipeline_file).parent_path().string(), selfBinDir(argv0),
                                  {"LCM_DEFAULT_URL=" + url});
  std::cout << "rgbd-launch: " << config.modules.size() << " modules from " << o.pipeline_file << ", LCM " << url
            << (isolated ? " (private network namespace)" : "") << ", logs in " << config.log_dir << std::endl;
  supervisor.startAll();
  for (const auto& p : supervisor.processes())
    std::cout << "  started " << p.spec.name << " (pid " << p.pid << "): " << p.argv[0] << std::endl;
  const bool failed = supervise(node, supervisor, statuses, o);
  std::cout << "rgbd-launch: stopping" << std::endl;
  supervisor.stopAll();
  nlohmann::json summary = statuses.summary();
  summary["restarts"] = nlohmann::json::object();
  for (const auto& p : supervisor.processes()) {
    summary["restarts"][p.spec.name] = p.restarts;
    std::cout << "  " << p.spec.name << ": " << p.last_exit << ", restarts " << p.restarts << std::endl;
  }
  printAgeChannel(summary, o.age_channel);
  // Channel names come off the wire: bytes that are not UTF-8 become U+FFFD, not an abort.
  if (!o.summary_file.empty())
    std::ofstream(o.summary_file) << summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  return failed ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-launch: runs the detection pipeline (capture, cloud-filter, segmenter, hog-detector, viewer, "
               "lcm-logger) as separate processes, restarts one that dies, prints their status"};
  LaunchOptions o;
  addOptions(app, o);
  if (int rc = parseCommandLine(app, argc, argv); rc >= 0) return rc;

  launcher::PipelineConfig config;
  try {
    config = launcher::loadPipelineConfig(o.pipeline_file);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-launch: " << e.what() << "\n";
    return 2;
  }
  if (!o.private_network.empty()) config.private_network = o.private_network;
  if (!o.log_dir.empty()) config.log_dir = o.log_dir;
  if (!o.lcm_url.empty()) config.lcm_url = o.lcm_url;
  const bool url_configured = !config.lcm_url.empty() || std::getenv("LCM_DEFAULT_URL");
  const bool isolate = config.private_network == "yes" || (config.private_network == "auto" && !url_configured);
  if (isolate) {
    if (const std::string why = launcher::enterPrivateNetwork(); !why.empty()) {
      std::cerr << "rgbd-launch: " << why << " (or pass --private-network no)\n";
      return 1;
    }
  }
  const std::string url = resolveLcmUrl(config.lcm_url);
  setenv("LCM_DEFAULT_URL", url.c_str(), 1);  // every module and lcm-logger inherit it
  try {
    return launch(config, url, isolate, o, argv[0]);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-launch: " << e.what() << "\n";
    return 1;
  }
}

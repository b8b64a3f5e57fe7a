// rgbd-monitor: watches every LCM channel, decodes and validates each message
// by its fingerprint, and prints rates, sizes, rejections and the modules'
// heartbeats (like `rostopic hz` for the whole pipeline).
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>

#include "rgbd/config.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/monitor/channel_monitor.hpp"

namespace {

struct Handler {
  rgbd::monitor::ChannelMonitor* monitor;
  int64_t count = 0;
  void handle(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    monitor->add(channel, rbuf->data, rbuf->data_size, rgbd::nowMicros());
    ++count;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-monitor: per-channel message counts, rates, sizes and rejections, and each module's status"};
  rgbd::NodeOptions node_options;
  node_options.module = "rgbd-monitor";
  rgbd::addNodeOptions(app, node_options);
  std::string channels = ".*";
  double duration = 0, print_period = 2.0;
  int64_t count = 0;
  std::string summary_file;
  bool quiet = false;
  app.add_option("--channels", channels, "Regular expression of the channels to watch")->capture_default_str();
  app.add_option("--duration", duration, "Stop after this many seconds (0 = until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--count", count, "Stop after this many messages (0 = no limit)")->check(CLI::NonNegativeNumber);
  app.add_option("--print-period", print_period, "Seconds between tables (0 = only at the end)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--summary", summary_file, "Write a JSON summary to this file at exit");
  app.add_flag("--quiet", quiet, "Print only the final table");
  rgbd::enableYamlConfig(app, "monitor");
  if (int rc = rgbd::parseCommandLine(app, argc, argv); rc >= 0) return rc;

  try {
    rgbd::LcmNode node(node_options);
    rgbd::monitor::ChannelMonitor monitor;
    Handler handler{&monitor};
    node.lcm().subscribe(channels, &Handler::handle, &handler);
    const int64_t start = rgbd::nowMicros();
    int64_t next_print = start + static_cast<int64_t>(print_period * 1e6);
    while (node.ok()) {
      node.spinOnce(50);
      const int64_t now = rgbd::nowMicros();
      if (duration > 0 && now - start >= duration * 1e6) break;
      if (count > 0 && handler.count >= count) break;
      if (!quiet && print_period > 0 && now >= next_print) {
        std::cout << monitor.table() << std::endl;
        next_print = now + static_cast<int64_t>(print_period * 1e6);
      }
    }
    std::cout << monitor.table() << std::flush;
    if (!summary_file.empty()) {
      std::ofstream out(summary_file);
      if (!out) {
        std::cerr << "rgbd-monitor: cannot write " << summary_file << "\n";
        return 1;
      }
      // Channel names come off the wire: bytes that are not UTF-8 become U+FFFD, not an abort.
      out << monitor.summary().dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "rgbd-monitor: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

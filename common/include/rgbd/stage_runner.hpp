#pragma once
// The main loop of a one-input, one-output stage (cloud-filter, segmenter):
// subscribe to In, run `work`, publish its Out. An input that validated but that
// `work` cannot use (a JPEG or zlib payload that does not decode, a grid that
// does not fit its camera) is counted as rejected on the input channel, like a
// message that failed validation.
#include <functional>
#include <string>
#include <utility>

#include "rgbd/latest_worker.hpp"
#include "rgbd/lcm_node.hpp"

namespace rgbd {

struct StageOptions {
  std::string input_channel;
  std::string output_channel;
  int queue = 1;             ///< LCM queue capacity of the input subscription
  bool latest_only = true;   ///< work on a thread of its own, always on the newest input
};

/// Runs the stage until SIGINT/SIGTERM; returns the process exit code.
/// `work` throws std::exception for an input it cannot use.
template <class In, class Out>
int runStage(LcmNode& node, const StageOptions& options, std::function<Out(const In&)> work) {
  if (!options.latest_only) {
    node.subscribe<In>(
        options.input_channel,
        [&](const In& msg) {
          try {
            node.publish(options.output_channel, work(msg));
          } catch (const std::exception& e) {
            node.reject(options.input_channel, e.what());
          }
        },
        options.queue);
    return node.run();
  }
  // Each input travels with its receipt time, so the status latency is receipt to publish.
  using TimedIn = std::pair<In, int64_t>;
  LatestWorker<TimedIn, Out> worker([&](const TimedIn& in) { return work(in.first); });
  node.subscribe<In>(
      options.input_channel,
      [&](const In& msg) {
        if (worker.offer(TimedIn(msg, node.handlingSince()))) node.countDropped(1);  // replaced before it started
      },
      options.queue);
  while (node.ok()) {
    // Short waits while working: a result goes out within ~2 ms of being ready.
    node.spinOnce(worker.busy() ? 2 : 50);
    while (auto r = worker.takeResult()) {
      if (r->error.empty()) {
        node.publish(options.output_channel, r->out, r->input.second);
      } else {
        node.reject(options.input_channel, r->error);
      }
    }
  }
  return node.run();  // ok() is false: the last heartbeat and the summary line
}

}  // namespace rgbd

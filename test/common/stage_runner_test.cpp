// runStage over memq://: an input that validates but does not decode is counted
// as rejected on the input channel (not lost silently), good inputs are worked on
// and published, and the status latency covers inputs worked on off the LCM thread.
#include <gtest/gtest.h>

#include "rgbd/frame_codec.hpp"
#include "rgbd/stage_runner.hpp"
#include "rgbd/status_t.hpp"
#include "test_messages.hpp"

using namespace rgbd;

namespace {

// A JPEG frame whose fields are all consistent and whose stream starts with the
// JPEG marker, but whose JPEG bytes after it are garbage.
frame_t undecodableFrame(int64_t seq) {
  frame_t f = test::makeFrame(32, 24, true, seq);
  for (size_t i = 2; i < f.color_data.size(); ++i) f.color_data[i] = 0x5a;
  return f;
}

class StageRunnerTest : public ::testing::TestWithParam<bool> {};

TEST_P(StageRunnerTest, UndecodablePayloadIsRejectedAndGoodOnesPublished) {
  ASSERT_EQ(validate(undecodableFrame(1)), "") << "the test input must pass validation";
  NodeOptions opts;
  opts.module = "test-stage";
  opts.lcm_url = "memq://";
  opts.status_period_s = 0.05;
  LcmNode node(opts);
  int outputs = 0;
  float max_latency_ms = 0;
  int heartbeats = 0;
  bool good_sent = false;
  node.subscribe<frame_t>("OUT", [&](const frame_t&) { ++outputs; }, 10, false);
  // Driven by the heartbeat, so that one input at a time is in the stage (the
  // latest-only worker would otherwise replace an input not yet started): the bad
  // input at the first beat, the good one once the bad one is counted, stop once
  // the good one is out and a beat has reported its latency (or after 10 s).
  node.subscribe<status_t>(
      "RGBD_STATUS",
      [&](const status_t& s) {
        max_latency_ms = std::max(max_latency_ms, s.latency_ms);
        if (++heartbeats == 1) {
          const frame_t bad = undecodableFrame(1);
          node.lcm().publish("IN", &bad);
        } else if (node.counters().rejected == 1 && !good_sent) {
          const frame_t good = test::makeFrame(32, 24, true, 2);
          node.lcm().publish("IN", &good);
          good_sent = true;
        }
        if ((outputs == 1 && max_latency_ms > 0) || heartbeats > 200) LcmNode::requestStop();
      },
      10, false);
  const int rc = runStage<frame_t, frame_t>(node, {"IN", "OUT", 10, GetParam()}, [](const frame_t& in) {
    decodeFrame(in);  // throws on the bad JPEG
    return in;
  });
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(outputs, 1);
  EXPECT_EQ(node.counters().rejected, 1);
  EXPECT_EQ(node.counters().rejected_by_channel.at("IN"), 1);
  EXPECT_NE(node.counters().last_error.find("rejected on IN"), std::string::npos) << node.counters().last_error;
  EXPECT_GT(max_latency_ms, 0.0f) << "receipt-to-publish latency missing from the status";
}

INSTANTIATE_TEST_SUITE_P(Modes, StageRunnerTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "LatestOnly" : "InHandler"; });

}  // namespace

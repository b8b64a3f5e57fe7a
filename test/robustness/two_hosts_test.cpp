// Two machines: two network namespaces joined by a veth pair (runOnTwoHosts),
// LCM with ttl=1. Host A runs kinect-capture (a generated TUM sequence folder,
// raw colour + zlib depth: lossless) and cloud-filter; host B runs segmenter
// and hog-detector. The detections equal those of the same processes on one
// machine (one private namespace, ttl=0) for every frame both runs processed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include <iostream>

#include "robustness_support.hpp"

using namespace rgbd;
using namespace rgbd::robustness;

namespace {

constexpr int kFrames = 24;
const std::string kTwoHostUrl = "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304";

// A fifth of the recorded 30 Hz, so that a loaded machine drops few frames (and
// $RGBD_TEST_SLOWDOWN times slower still: scripts/sanitize.sh sets 4, instrumented
// modules take ~4x longer a frame); recorded capture times, so both runs publish the
// same frames bit for bit.
std::string capture(const std::string& seq) {
  double slowdown = 1.0;
  if (const char* s = std::getenv("RGBD_TEST_SLOWDOWN")) slowdown = std::max(1.0, std::atof(s));
  return bin("kinect-capture") + " --source tum:" + seq + " --color-encoding raw --depth-encoding zlib --stamp recorded " +
         "--speed " + std::to_string(0.2 / slowdown) + " > /dev/null 2>&1\n";
}

std::string consumers(const std::string& log) {
  return "lcm-logger --quiet -c 'RGBD_DETECTIONS|RGBD_STATUS' " + log + " & G=$!\n" + bin("hog-detector") +
         " > /dev/null 2>&1 & D=$!\n" + bin("segmenter") + " > /dev/null 2>&1 & S=$!\n";
}

const std::string kStopConsumers =
    "sleep 2.5\nkill -INT $S $D; wait $S; echo segmenter-exit=$?; wait $D; echo detector-exit=$?\n"
    "sleep 0.3; kill -INT $G; wait $G\n";

}  // namespace

TEST(TwoHosts, CaptureAndFilterOnOneSegmenterAndDetectorOnTheOtherGiveTheSingleMachineDetections) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const std::string seq = dir.str() + "/seq";
  const test::CommandResult made =
      test::runShell(bin("rgbd-synth") + " --preset seg09-floor --frames " + std::to_string(kFrames) + " --out " + seq);
  ASSERT_EQ(made.exit_code, 0) << made.output;

  // One machine.
  const std::string one_log = dir.str() + "/one.lcmlog";
  const test::CommandResult one = test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n" + consumers(one_log) + bin("cloud-filter") +
      " > /dev/null 2>&1 & F=$!\n" + waitForHeartbeats(one_log, {"segmenter", "hog-detector", "cloud-filter"}) +
      "sleep 0.3\n" + capture(seq) + "echo capture-exit=$?\n" + kStopConsumers +
      "kill -INT $F; wait $F; echo filter-exit=$?\n");
  ASSERT_NE(one.output.find("capture-exit=0"), std::string::npos) << one.output;
  ASSERT_NE(one.output.find("detector-exit=0"), std::string::npos) << one.output;

  // Two machines: B (consumers) says when it listens, A says when it is done.
  const std::string two_log = dir.str() + "/two.lcmlog", ready = dir.str() + "/b-ready", done = dir.str() + "/a-done";
  const auto [a, b] = test::runOnTwoHosts(
      "export LCM_DEFAULT_URL='" + kTwoHostUrl + "'\n"
      "i=0; while [ ! -f " + ready + " ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i+1)); done\n" +
      bin("cloud-filter") + " > /dev/null 2>&1 & F=$!\nsleep 2\n" + capture(seq) +
      "echo capture-exit=$?\nsleep 2\nkill -INT $F; wait $F; echo filter-exit=$?\ntouch " + done + "\n",
      "export LCM_DEFAULT_URL='" + kTwoHostUrl + "'\n" + consumers(two_log) +
      waitForHeartbeats(two_log, {"segmenter", "hog-detector"}) + "touch " + ready +
      "\ni=0; while [ ! -f " + done + " ] && [ $i -lt 400 ]; do sleep 0.1; i=$((i+1)); done\n" + kStopConsumers);
  ASSERT_NE(a.output.find("capture-exit=0"), std::string::npos) << "host A:\n" << a.output << "host B:\n" << b.output;
  ASSERT_NE(a.output.find("filter-exit=0"), std::string::npos) << a.output;
  ASSERT_NE(b.output.find("detector-exit=0"), std::string::npos) << b.output;

  const auto single = bySeq(readDetections(one_log)), split = bySeq(readDetections(two_log));
  // The heartbeats of host A's modules crossed the link too.
  const auto last = lastStatus(readStatuses(two_log));
  EXPECT_TRUE(last.count("cloud-filter") && last.count("kinect-capture")) << "no heartbeat from host A";
  int compared = 0;
  for (const auto& [s, list] : split) {
    const auto ref = single.find(s);
    if (ref == single.end()) continue;
    EXPECT_EQ(difference(list, ref->second), "") << "frame " << s;
    ++compared;
  }
  std::cout << "[ two hosts ] one machine: " << single.size() << " of " << kFrames << " frames detected; two machines: "
            << split.size() << "; " << compared << " compared, all identical"
            << (last.count("hog-detector") ? ", detector dropped " + std::to_string(last.at("hog-detector").dropped) : "")
            << "\n";
  // Raw 640x480 frames (921,600 bytes of colour) cross the veth link; how many get through
  // the pipeline depends on the machine's load, but a good part must.
  EXPECT_GE(split.size(), static_cast<size_t>(kFrames / 3)) << a.output << b.output;
  EXPECT_GE(compared, kFrames / 4);
}

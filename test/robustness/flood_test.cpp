// A flood of invalid messages on every channel against the running modules
// (cloud-filter, segmenter, hog-detector, rgbd-viewer, rgbd-monitor): random
// bytes, random bytes behind the right fingerprint, and valid-looking messages
// with one inconsistent field (rgbd-test-publisher --mode flood; it checks
// each fails decodeAndValidate before sending). Every one is rejected and
// counted in the modules' status_t, none crashes, and the good frames sent
// afterwards are processed into detections.
#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "robustness_support.hpp"

using namespace rgbd;
using namespace rgbd::robustness;

TEST(Flood, InvalidMessagesOnEveryChannelAreRejectedAndCountedAndGoodFramesStillFlow) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const std::string frames_log = dir.str() + "/frames.lcmlog", log = dir.str() + "/run.lcmlog",
                    monitor = dir.str() + "/monitor.json";
  const test::CommandResult made =
      test::runShell(bin("rgbd-synth") + " --preset seg09-floor --frames 12 --lcm-log " + frames_log);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  constexpr int kPerChannel = 240;
  // 1200 messages at 400 a second: paced so that LCM's bounded queues (2 per frame
  // subscription) do not overflow while a module is descheduled on a loaded machine.
  const test::CommandResult r = test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n" + bin("rgbd-monitor") +
      " --quiet --print-period 0 --summary " + monitor + " > /dev/null 2>&1 & M=$!\n"
      "lcm-logger --quiet -c 'RGBD_DETECTIONS|RGBD_STATUS' " + log + " & G=$!\n" +
      bin("hog-detector") + " > " + dir.str() + "/detector.txt 2>&1 & D=$!\n" +
      bin("segmenter") + " > " + dir.str() + "/segmenter.txt 2>&1 & S=$!\n" +
      bin("cloud-filter") + " > " + dir.str() + "/filter.txt 2>&1 & F=$!\n" +
      bin("rgbd-viewer") + " --out " + dir.str() + "/viewer --every 1000 > " + dir.str() +
      "/viewer.txt 2>&1 & V=$!\n" +
      waitForHeartbeats(log, {"cloud-filter", "segmenter", "hog-detector", "rgbd-viewer"}) + "sleep 0.3\n" +
      bin("rgbd-test-publisher") + " --mode flood --count " + std::to_string(kPerChannel) + " --rate 400 --seed 7\n"
      "sleep 1\necho good-start=$(date +%s%6N)\n"
      "lcm-logplayer -s 0.25 " + frames_log + "\nsleep 3\n"
      "for p in M D S F V; do eval \"kill -0 \\$$p\" && echo alive-$p; done\n"
      "kill -INT $D $S $F $V; wait $D; echo exit-D=$?; wait $S; echo exit-S=$?; wait $F; echo exit-F=$?; "
      "wait $V; echo exit-V=$?\n"
      "sleep 0.3; kill -INT $M $G; wait $M; echo exit-M=$?; wait $G\n");
  const std::string logs = test::readFile(dir.str() + "/detector.txt") + test::readFile(dir.str() + "/segmenter.txt") +
                           test::readFile(dir.str() + "/filter.txt") + test::readFile(dir.str() + "/viewer.txt");
  for (const std::string p : {"M", "D", "S", "F", "V"}) {
    EXPECT_NE(r.output.find("alive-" + p + "\n"), std::string::npos) << p << " died\n" << r.output << logs;
    EXPECT_NE(r.output.find("exit-" + p + "=0"), std::string::npos) << p << "\n" << r.output << logs;
  }
  for (const std::string c : {"RGBD_FRAME", "RGBD_CLOUD", "RGBD_SEGMENTS", "RGBD_DETECTIONS", "RGBD_STATUS"})
    ASSERT_EQ(int64Of(r.output, "flood " + c), kPerChannel) << r.output;

  // Each module's last heartbeat: its rejects are the flood on the channels it reads, and
  // nothing it accepted was flood: received - rejected is at most the good messages sent to it
  // (the 12 frames, and what the stages before it published). udpm over loopback may lose
  // a message (a 200 kB flood message is 14 fragments) or LCM's queue of 2 may drop one
  // while the module is descheduled: at most 1% of the flood.
  const auto last = lastStatus(readStatuses(log));
  for (const std::string m : {"cloud-filter", "segmenter", "hog-detector", "rgbd-viewer"})
    ASSERT_TRUE(last.count(m)) << m << " sent no heartbeat\n" << r.output << logs;
  const int64_t frames = 12, clouds = last.at("cloud-filter").published, segments = last.at("segmenter").published,
                lists = last.at("hog-detector").published;
  struct Expect {
    int64_t flood, good;
  };
  const std::map<std::string, Expect> expected = {{"cloud-filter", {kPerChannel, frames}},  // RGBD_FRAME
                                                  {"segmenter", {kPerChannel, clouds}},     // RGBD_CLOUD
                                                  {"hog-detector", {2 * kPerChannel, frames + segments}},
                                                  {"rgbd-viewer", {3 * kPerChannel, frames + segments + lists}}};
  for (const auto& [module, want] : expected) {
    const status_t& s = last.at(module);
    std::cout << "[ flood ] " << module << ": rejected " << s.rejected << " of " << want.flood
              << " sent on its channels; received " << s.received << " (good ones sent to it: " << want.good
              << "), published " << s.published << "; last error: " << s.last_error << "\n";
    EXPECT_LE(s.rejected, want.flood) << module;
    EXPECT_GE(s.rejected, want.flood - want.flood / 100) << module;
    EXPECT_LE(s.received - s.rejected, want.good) << module << " accepted a flood message";
    EXPECT_NE(s.last_error.find("rejected on"), std::string::npos) << module << ": " << s.last_error;
  }
  // The monitor decodes every channel (RGBD_STATUS included) by fingerprint.
  const auto m = nlohmann::json::parse(test::readFile(monitor));
  for (const std::string c : {"RGBD_FRAME", "RGBD_CLOUD", "RGBD_SEGMENTS", "RGBD_DETECTIONS", "RGBD_STATUS"}) {
    ASSERT_TRUE(m["channels"].contains(c)) << c;
    std::cout << "[ flood ] rgbd-monitor " << c << ": rejected " << m["channels"][c]["rejected"] << ", "
              << m["channels"][c]["reasons"].size() << " distinct reasons\n";
    EXPECT_LE(m["channels"][c]["rejected"].get<int64_t>(), kPerChannel) << c;
    EXPECT_GE(m["channels"][c]["rejected"].get<int64_t>(), kPerChannel - kPerChannel / 100) << c;
  }

  // The good frames afterwards went all the way through.
  const int64_t good_start = int64Of(r.output, "good-start");
  int after = 0;
  for (const auto& d : readDetections(log)) after += d.t > good_start;
  std::cout << "[ flood ] " << after << " detection lists of the 12 good frames sent after the flood\n";
  EXPECT_GE(after, 3) << r.output << logs;
}

// lcm-logplayer at 1x, 2x and 4x: the frames of a generated sequence (rgbd-synth
// --lcm-log, raw encodings) replayed into cloud-filter -> segmenter ->
// hog-detector over udpm. Every frame the pipeline processed at 2x or 4x has
// exactly the detections of the 1x run (the detector is deterministic per
// (frame, segments) pair), and what it did not process is counted as dropped
// in the modules' status.
#include <gtest/gtest.h>

#include <iostream>

#include "robustness_support.hpp"

using namespace rgbd;
using namespace rgbd::robustness;

namespace {

constexpr int kFrames = 40;
// The log is re-timed to 10 Hz (4 s): at 1x a loaded 2-core machine still processes most frames,
// and 4x (40 Hz) is beyond the sensor's rate.
constexpr int64_t kPeriodUs = 100000;

struct Replay {
  test::CommandResult result;
  std::vector<Timed<detection_list_t>> detections;
  std::map<std::string, status_t> last;
};

Replay replay(const test::TempDir& dir, const std::string& frames_log, double speed) {
  const std::string log = dir.str() + "/x" + std::to_string(static_cast<int>(speed)) + ".lcmlog";
  Replay run;
  // Debian's lcm-logplayer takes --lcm-url=URL (or LCM_DEFAULT_URL); -s is its speed.
  run.result = test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n"
      "lcm-logger --quiet -c 'RGBD_DETECTIONS|RGBD_STATUS' " + log + " & G=$!\n" +
      bin("hog-detector") + " > /dev/null 2>&1 & D=$!\n" + bin("segmenter") + " > /dev/null 2>&1 & S=$!\n" +
      bin("cloud-filter") + " > /dev/null 2>&1 & F=$!\n" +
      waitForHeartbeats(log, {"cloud-filter", "segmenter", "hog-detector"}) + "sleep 0.3\n"
      "lcm-logplayer -s " + std::to_string(speed) + " " + frames_log + "\necho played\n"
      // Let the last frames through, then stop: the last heartbeat (STOPPING) holds the counters.
      "sleep 3\nkill -INT $F $S $D; wait $F $S $D; echo stopped=$?\nsleep 0.3\nkill -INT $G; wait $G\n");
  run.detections = readDetections(log);
  run.last = lastStatus(readStatuses(log));
  return run;
}

}  // namespace

TEST(ReplaySpeed, AtTwoAndFourTimesTheProcessedFramesHaveTheDetectionsOfTheOneTimesRun) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const std::string synth_log = dir.str() + "/synth.lcmlog", frames_log = dir.str() + "/frames.lcmlog";
  const test::CommandResult made = test::runShell(bin("rgbd-synth") + " --preset seg09-floor --frames " +
                                                  std::to_string(kFrames) + " --lcm-log " + synth_log);
  ASSERT_EQ(made.exit_code, 0) << made.output;
  {
    lcm::LogFile in(synth_log, "r"), out(frames_log, "w");
    ASSERT_TRUE(in.good() && out.good());
    int64_t n = 0;
    for (const lcm::LogEvent* e = in.readNextEvent(); e; e = in.readNextEvent(), ++n) {
      lcm::LogEvent copy = *e;
      copy.timestamp = 1700000000000000 + n * kPeriodUs;
      ASSERT_EQ(out.writeEvent(&copy), 0);
    }
    ASSERT_EQ(n, kFrames);
  }

  const Replay x1 = replay(dir, frames_log, 1.0);
  ASSERT_NE(x1.result.output.find("played"), std::string::npos) << x1.result.output;
  const auto reference = bySeq(x1.detections);
  ASSERT_GE(reference.size(), static_cast<size_t>(kFrames / 4)) << x1.result.output;

  for (const double speed : {2.0, 4.0}) {
    const Replay run = replay(dir, frames_log, speed);
    ASSERT_NE(run.result.output.find("played"), std::string::npos) << run.result.output;
    const auto got = bySeq(run.detections);
    ASSERT_FALSE(got.empty()) << "no detections at " << speed << "x\n" << run.result.output;
    int compared = 0;
    for (const auto& [seq, list] : got) {
      ASSERT_GE(seq, 0);
      ASSERT_LT(seq, kFrames);
      const auto ref = reference.find(seq);
      if (ref == reference.end()) continue;  // dropped at 1x
      EXPECT_EQ(difference(list, ref->second), "") << "frame " << seq << " at " << speed << "x";
      ++compared;
    }
    EXPECT_GT(compared, 0) << speed << "x shares no processed frame with 1x";

    // Drops are counted, never silent: each frame the detector did not answer is counted as
    // dropped by some stage (the filter's or segmenter's input gaps, the detector's unjoined
    // frames), except those a stage had not yet seen the end of (at most the detector's join
    // buffer of 8 plus the LCM queues of 2).
    ASSERT_EQ(run.last.count("cloud-filter") + run.last.count("segmenter") + run.last.count("hog-detector"), 3u)
        << run.result.output;
    const int64_t dropped = run.last.at("cloud-filter").dropped + run.last.at("segmenter").dropped +
                            run.last.at("hog-detector").dropped;
    const int64_t missing = kFrames - static_cast<int64_t>(got.size());
    std::cout << "[ replay ] " << speed << "x: " << got.size() << " of " << kFrames << " frames detected ("
              << compared << " compared with 1x: identical), dropped: cloud-filter "
              << run.last.at("cloud-filter").dropped << ", segmenter " << run.last.at("segmenter").dropped
              << ", hog-detector " << run.last.at("hog-detector").dropped << "; 1x detected " << reference.size()
              << "\n";
    EXPECT_GE(dropped + 12, missing) << "frames vanished without being counted";
  }
}

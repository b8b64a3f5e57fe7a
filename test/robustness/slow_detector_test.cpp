// A slow detector: the real hog-detector process is throttled from outside by
// SIGSTOP/SIGCONT duty cycling of its pid (stopped 250 ms of every 300 ms, so
// it has a sixth of its time) while capture publishes at 30 Hz. Capture,
// cloud-filter and segmenter keep their rate (their own heartbeats); the
// detector's output refers to recent frames (its seq stays close to the
// newest frame's), its dropped counter grows instead of a queue, and its
// resident memory stays flat.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "robustness_support.hpp"

using namespace rgbd;
using namespace rgbd::robustness;

TEST(SlowDetector, UpstreamKeepsItsRateTheDetectorWorksOnRecentFramesAndDropsTheRest) {
  RGBD_REQUIRE_NETNS();
  test::TempDir dir;
  const std::string log = dir.str() + "/run.lcmlog";
  const test::CommandResult r = test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n"
      "lcm-logger --quiet -c 'RGBD_FRAME|RGBD_DETECTIONS|RGBD_STATUS' " + log + " & G=$!\n" +
      bin("hog-detector") + " > " + dir.str() + "/detector.txt 2>&1 & D=$!\n" +
      bin("segmenter") + " > /dev/null 2>&1 & S=$!\n" +
      bin("cloud-filter") + " > /dev/null 2>&1 & F=$!\n"
      "sleep 1\n" +
      bin("kinect-capture") + " --source synthetic:suite --loop --max-rate 30 --stamp now > /dev/null 2>&1 & C=$!\n"
      // Phase 1 (free running) 6 s, phase 2 (throttled) 9 s.
      "sleep 6\n"
      "echo throttle-start=$(date +%s%6N)\n" +
      printRss("rss-start", "D") +
      "end=$(( $(date +%s) + 9 )); n=0\n"
      "while [ $(date +%s) -lt $end ]; do kill -STOP $D; sleep 0.25; kill -CONT $D; sleep 0.05; n=$((n+1));"
      " [ $n -eq 15 ] && " + printRss("rss-mid", "D") + " done\n"
      "echo throttle-end=$(date +%s%6N)\n" +
      printRss("rss-end", "D") +
      "kill -INT $C $F $S $D; wait $C $F $S; wait $D; echo detector-exit=$?\n"
      "sleep 0.3; kill -INT $G; wait $G\n");
  ASSERT_NE(r.output.find("detector-exit=0"), std::string::npos) << r.output << test::readFile(dir.str() + "/detector.txt");
  const int64_t t0 = int64Of(r.output, "throttle-start"), t1 = int64Of(r.output, "throttle-end");
  ASSERT_GT(t0, 0);
  ASSERT_GT(t1, t0);

  // Rates from the heartbeats: 2 s after start to the throttle, and 1 s into the throttle to its end.
  const auto statuses = readStatuses(log);
  ASSERT_FALSE(statuses.empty()) << r.output;
  const int64_t free_from = t0 - 4000000;
  for (const std::string m : {"kinect-capture", "cloud-filter", "segmenter"}) {
    const double before = meanOutputHz(statuses, m, free_from, t0), during = meanOutputHz(statuses, m, t0 + 1000000, t1);
    std::cout << "[ slow detector ] " << m << ": " << before << " Hz before, " << during << " Hz while throttled\n";
    ASSERT_GT(before, 0) << m << " sent no heartbeat before the throttle";
    // Not slowed by the slow consumer (a throttled detector leaves them more CPU, if anything).
    EXPECT_GE(during, 0.8 * before - 1.0) << m;
  }
  const double det_before = meanOutputHz(statuses, "hog-detector", free_from, t0),
               det_during = meanOutputHz(statuses, "hog-detector", t0 + 1000000, t1);
  std::cout << "[ slow detector ] hog-detector: " << det_before << " Hz before, " << det_during << " Hz throttled\n";

  // Dropped: from the detector's heartbeats at the start and the end of the throttle.
  int64_t dropped_start = -1, dropped_end = -1;
  for (const auto& s : statuses)
    if (s.msg.module == "hog-detector") {
      if (s.t <= t0 + 1000000) dropped_start = s.msg.dropped;
      if (s.t <= t1) dropped_end = s.msg.dropped;
    }
  ASSERT_GE(dropped_start, 0);

  // Recent frames: when a detection list leaves the detector, how far behind the newest frame is it?
  lcm::LogFile file(log, "r");
  ASSERT_TRUE(file.good());
  int64_t newest = -1, max_lag = 0, lists = 0, lag_sum = 0, frames = 0;
  for (const lcm::LogEvent* e = file.readNextEvent(); e; e = file.readNextEvent()) {
    const bool inside = e->timestamp > t0 + 1000000 && e->timestamp < t1;
    if (e->channel == "RGBD_FRAME") {
      frame_t f;
      if (f.decode(e->data, 0, e->datalen) > 0) newest = std::max(newest, f.seq);
      frames += inside;
    } else if (e->channel == "RGBD_DETECTIONS" && inside) {
      detection_list_t d;
      if (d.decode(e->data, 0, e->datalen) > 0 && newest >= d.seq) {
        max_lag = std::max(max_lag, newest - d.seq);
        lag_sum += newest - d.seq;
        ++lists;
      }
    }
  }
  ASSERT_GT(lists, 3) << "the throttled detector published (almost) nothing\n" << r.output;
  const int64_t dropped = dropped_end - dropped_start;
  std::cout << "[ slow detector ] while throttled: " << frames << " frames published, " << lists
            << " detection lists, hog-detector dropped " << dropped << " (" << dropped_start
            << " before); lag of a list behind the newest frame: mean " << double(lag_sum) / lists << ", max "
            << max_lag << " frames\n";
  // Every frame it did not answer is counted, bar the few in its join buffer (8) and the
  // frames at the window's edges.
  EXPECT_GE(dropped, frames - lists - 20);
  EXPECT_GT(dropped, 0);
  // A queue would fall further behind with every frame; the bounded join buffer (8 frames)
  // and a 250 ms stop (~8 frames at 30 Hz) bound the lag.
  EXPECT_LE(max_lag, 45);

  const int64_t rss0 = int64Of(r.output, "rss-start"), rss_mid = int64Of(r.output, "rss-mid"),
                rss1 = int64Of(r.output, "rss-end");
  std::cout << "[ slow detector ] hog-detector RSS " << rss0 << " kB at the start of the throttle, " << rss_mid
            << " kB mid-way, " << rss1 << " kB at the end\n";
  ASSERT_GT(rss0, 0) << r.output;
  EXPECT_LE(rss1, rss0 * 1.15) << "RSS grew: frames are queueing";
}

// kill -9 of one module while frames flow through the launched pipeline:
// the launcher restarts it, the others keep running (same pid, no restart),
// and detections resume. The recovery time is measured from the kill to the
// first detection list of a frame captured after the kill, as lcm-logger
// received it, and printed.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "robustness_support.hpp"

using namespace rgbd;
using namespace rgbd::robustness;

namespace {

// The main job's modules and restart delay (config/pipeline.yaml), without the
// viewer; the logger records only what the test reads.
std::string pipelineYaml(const std::string& log_dir) {
  return "log_dir: " + log_dir +
         "\nprivate_network: yes\nrestart_delay_s: 0.2\nstop_timeout_s: 3.0\nmodules:\n"
         "  - name: lcm-logger\n    command: [lcm-logger, --quiet, -c, 'RGBD_DETECTIONS|RGBD_STATUS', '{log_dir}/run.lcmlog']\n"
         "  - name: hog-detector\n    command: [hog-detector]\n"
         "  - name: segmenter\n    command: [segmenter]\n"
         "  - name: cloud-filter\n    command: [cloud-filter]\n"
         "  - name: kinect-capture\n    command: [kinect-capture, --source, 'synthetic:suite', --loop, --max-rate, '30', "
         "--stamp, now]\n";
}

class KillOneModule : public ::testing::TestWithParam<std::string> {};

TEST_P(KillOneModule, TheLauncherRestartsItTheOthersKeepRunningAndDetectionsResume) {
  RGBD_REQUIRE_NETNS();
  const std::string victim = GetParam();
  test::TempDir dir;
  const std::string pipeline = dir.str() + "/pipeline.yaml", logs = dir.str() + "/logs";
  std::ofstream(pipeline) << pipelineYaml(logs);
  const std::string summary = dir.str() + "/summary.json";
  // Warm up until detections flow (at most 15 s: the machine may be loaded), kill, watch for 5 s.
  const test::CommandResult r = test::runShell(
      bin("rgbd-launch") + " " + pipeline + " --duration 30 --print-period 0 --summary " + summary + " > " +
      dir.str() + "/launch.txt 2>&1 &\nL=$!\n"
      "i=0; while [ $i -lt 150 ]; do sleep 0.1; i=$((i+1)); "
      "[ -s " + logs + "/run.lcmlog ] && grep -q RGBD_DETECTIONS " + logs + "/run.lcmlog && break; done\n"
      "sleep 1\n"
      "for m in hog-detector segmenter cloud-filter kinect-capture lcm-logger; do echo \"before-$m=$(pgrep -P $L -x $m)\"; done\n"
      "V=$(pgrep -P $L -x " + victim + ")\n"
      "echo kill-time=$(date +%s%6N)\nkill -9 $V\nsleep 5\n"
      "for m in hog-detector segmenter cloud-filter kinect-capture lcm-logger; do echo \"after-$m=$(pgrep -P $L -x $m)\"; done\n"
      "kill -TERM $L\nwait $L\necho launch-exit=$?\ncat " + dir.str() + "/launch.txt\n");
  ASSERT_NE(r.output.find("launch-exit=0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(victim + " killed by signal 9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(victim + " restarted"), std::string::npos) << r.output;

  // The others kept their process; the victim has a new one.
  for (const std::string m : {"hog-detector", "segmenter", "cloud-filter", "kinect-capture", "lcm-logger"}) {
    const std::string before = valueOf(r.output, "before-" + m), after = valueOf(r.output, "after-" + m);
    ASSERT_FALSE(before.empty()) << m << " was not running before the kill\n" << r.output;
    ASSERT_FALSE(after.empty()) << m << " is not running after the kill\n" << r.output;
    if (m == victim) EXPECT_NE(before, after) << m;
    else EXPECT_EQ(before, after) << m << " was restarted too";
  }
  const auto s = nlohmann::json::parse(test::readFile(summary));
  for (const auto& [name, restarts] : s["restarts"].items())
    EXPECT_EQ(restarts.get<int>(), name == victim ? 1 : 0) << name;

  // Detections resume: the first list of a frame captured after the kill.
  const int64_t kill_time = int64Of(r.output, "kill-time");
  ASSERT_GT(kill_time, 0) << r.output;
  const auto detections = readDetections(logs + "/run.lcmlog");
  int before = 0, after = 0;
  int64_t first_after = -1;
  for (const auto& d : detections) {
    if (d.t < kill_time) ++before;
    if (d.msg.utime > kill_time) {
      ++after;
      if (first_after < 0) first_after = d.t;
    }
  }
  ASSERT_GT(before, 0) << "no detections before the kill\n" << r.output;
  ASSERT_GT(first_after, 0) << "no detections of frames captured after the kill\n" << r.output;
  const double recovery_s = (first_after - kill_time) / 1e6;
  // The restarted module's heartbeats come from its new pid.
  const int64_t new_pid = int64Of(r.output, "after-" + victim);
  bool heard = false;
  for (const auto& st : readStatuses(logs + "/run.lcmlog")) heard |= st.msg.pid == new_pid && st.msg.module == victim;
  EXPECT_TRUE(heard) << "no heartbeat from the restarted " << victim;
  std::cout << "[ kill -9 ] " << victim << ": recovery " << recovery_s << " s (kill to first detection of a new frame; "
            << "restart delay 0.2 s included), detection lists " << before << " before, " << after
            << " of new frames in the 5 s after\n";
  EXPECT_LT(recovery_s, 5.0);
  EXPECT_GE(after, 3);
}

INSTANTIATE_TEST_SUITE_P(Modules, KillOneModule,
                         ::testing::Values("kinect-capture", "cloud-filter", "segmenter", "hog-detector"),
                         rgbd::test::DashlessName());

}  // namespace

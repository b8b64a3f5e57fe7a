// The rgbd-viewer program itself, fed from an LCM log through LCM's file://
// provider (another process, no network): it writes the PNG, and with
// --display it opens a real HighGUI window on a virtual X server (Xvfb).
#include <gtest/gtest.h>

#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/segment_list_t.hpp"
#include "scene.hpp"
#include "test_log.hpp"
#include "test_support.hpp"

using namespace rgbd;
using namespace rgbd::viewer::test;

namespace {

template <class T>
void writeEvent(lcm::LogFile& log, const std::string& channel, const T& msg, int64_t t) {
  ASSERT_TRUE(rgbd::test::appendToLog(log, channel, msg, t));
}

// A log of frames 1..n with their segments and detections.
std::string writeLog(const std::filesystem::path& dir, int n) {
  const std::string path = (dir / "run.lcmlog").string();
  lcm::LogFile log(path, "w");
  for (int seq = 1; seq <= n; ++seq) {
    const RgbdFrame f = makeFrame(seq);
    writeEvent(log, kFrameChannel, encodeFrame(f, FrameEncoding{}), f.utime);
    writeEvent(log, kSegmentsChannel, toMessage(makeSegmentation(f)), f.utime + 10);
    writeEvent(log, kDetectionsChannel, toMessage(makeDetections(f, f.camera.backProject(235, 100, 1.9))),
               f.utime + 20);
  }
  return path;
}

std::string viewerProgram() { return rgbd::test::binDir() + "/rgbd-viewer"; }

}  // namespace

TEST(ViewerProgram, ReplaysALogIntoPngs) {
  rgbd::test::TempDir dir;
  const std::string log = writeLog(dir.path(), 3);
  const std::string out = (dir.path() / "png").string();
  const auto r = rgbd::test::runShell("timeout 20 " + viewerProgram() + " --lcm-url 'file://" + log +
                                      "?speed=0' --out " + out + " --max-frames 3 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rendered 3,"), std::string::npos) << r.output;
  for (const char* name : {"frame_000001.png", "frame_000002.png", "frame_000003.png"}) {
    const cv::Mat png = cv::imread(out + "/" + name);
    ASSERT_FALSE(png.empty()) << name << "\n" << r.output;
    EXPECT_EQ(png.cols, 3 * kWidth);
  }
}

TEST(ViewerProgram, DisplaysInAWindowOnAVirtualXServer) {
  if (rgbd::test::runShell("command -v xvfb-run").exit_code != 0) GTEST_SKIP() << "xvfb-run is not installed";
  rgbd::test::TempDir dir;
  const std::string log = writeLog(dir.path(), 2);
  const auto r = rgbd::test::runShell("timeout 30 xvfb-run -a " + viewerProgram() + " --display --lcm-url 'file://" + log +
                                      "?speed=0' --max-frames 2 2>&1");
  // It exits by itself only after showing --max-frames panels (else timeout says 124).
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rendered 2,"), std::string::npos) << r.output;
}

TEST(ViewerProgram, WindowOpenWithoutFramesStopsCleanlyOnSigterm) {
  if (rgbd::test::runShell("command -v xvfb-run").exit_code != 0) GTEST_SKIP() << "xvfb-run is not installed";
  // SIGTERM only once the node is up (its "LCM ... (pid" line comes after the handlers are
  // installed): a fixed sleep lost that race on a loaded machine.
  rgbd::test::TempDir dir;
  const std::string log = dir.str() + "/viewer.log";
  const auto r = rgbd::test::runShell(
      "timeout 60 xvfb-run -a sh -c '" + viewerProgram() + " --display --lcm-url memq:// > " + log +
      " 2>&1 & p=$!; i=0; while ! grep -q \"(pid\" " + log +
      " && [ $i -lt 200 ]; do sleep 0.1; i=$((i+1)); done; sleep 0.5; kill -TERM $p; wait $p; e=$?; cat " + log +
      "; exit $e' 2>&1");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rendered 0,"), std::string::npos) << r.output;
}

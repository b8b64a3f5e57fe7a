// kinect-capture's CaptureLoop over LCM's in-process memq:// provider, on small
// sources registered by the test ("counting:N" files and live devices that are
// absent at first or lost after some frames): what is published, renumbered,
// decimated and retried, and the exit code when a file source fails.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <string>

#include "rgbd/capture/capture_loop.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/status_t.hpp"

using namespace rgbd;
using namespace rgbd::capture;

namespace {

// Frames 0..frames-1 of 8x6 pixels whose depth is 100 + the frame's index, 33 ms
// apart. A live one throws after `fail_after` frames (the device is lost); a file
// one throws there too (an unreadable file).
class CountingSource : public FrameSource {
 public:
  CountingSource(int frames, bool live, int fail_after) : frames_(frames), live_(live), fail_after_(fail_after) {}
  bool next(RgbdFrame& f) override {
    if (fail_after_ >= 0 && index_ == fail_after_) throw SourceError(name() + ": lost", live_);
    if (index_ >= frames_) return false;
    f.color = cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));
    f.depth = cv::Mat(6, 8, CV_16UC1, cv::Scalar(100 + index_));
    f.camera.width = 8;
    f.camera.height = 6;
    f.camera.fx = f.camera.fy = 10;
    f.camera.cx = 3.5;
    f.camera.cy = 2.5;
    f.utime = 5000000 + index_ * 33333;
    f.seq = index_++;
    f.source = name();
    return true;
  }
  std::string name() const override { return live_ ? "live-counting" : "counting"; }
  bool live() const override { return live_; }

 private:
  int frames_;
  bool live_;
  int fail_after_;
  int index_ = 0;
};

std::atomic<int> g_live_opens{0};

void registerTestSources() {
  // counting:N = N frames; counting:N!K = fails at frame K.
  registerSourceScheme("counting", [](const std::string& rest, const SourceOptions&) {
    const size_t bang = rest.find('!');
    const int fail_after = bang == std::string::npos ? -1 : std::stoi(rest.substr(bang + 1));
    return std::make_unique<CountingSource>(std::stoi(rest), false, fail_after);
  });
  // live:A,K = absent for the first A opens, then 1000 frames, lost at frame K of each open.
  registerSourceScheme("live", [](const std::string& rest, const SourceOptions&) -> std::unique_ptr<FrameSource> {
    const int absent = std::stoi(rest), lost_at = std::stoi(rest.substr(rest.find(',') + 1));
    if (g_live_opens++ < absent) throw SourceError("live:" + rest + ": no device", true);
    return std::make_unique<CountingSource>(1000, true, lost_at);
  });
}

NodeOptions memq() {
  NodeOptions o;
  o.module = "kinect-capture";
  o.lcm_url = "memq://";
  o.status_period_s = 3600;
  return o;
}

struct Received {
  std::vector<frame_t> frames;
  std::vector<status_t> status;
};

// The loop publishes and spins on the same node, so it receives its own messages.
void listen(LcmNode& node, Received& r) {
  node.subscribe<frame_t>(kFrameChannel, [&r](const frame_t& m) { r.frames.push_back(m); }, 1000, false);
  node.subscribe<status_t>(kStatusChannel, [&r](const status_t& m) { r.status.push_back(m); }, 1000, false);
}

// Handles what is still queued (one message per spinOnce).
void drain(LcmNode& node) {
  for (int i = 0; i < 100; ++i) node.spinOnce(0);
}

SourceOptions source(const std::string& uri) {
  SourceOptions s;
  s.uri = uri;
  return s;
}

class CaptureLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { registerTestSources(); }
  void SetUp() override {
    g_live_opens = 0;
    listen(node, r);
  }
  // Runs the loop to its end and handles what it published; returns its exit code.
  int run(CaptureLoop& loop) {
    const int rc = loop.run();
    drain(node);
    return rc;
  }
  LcmNode node{memq()};
  Received r;
};

CaptureOptions flatOut() {
  CaptureOptions o;
  o.speed = 0;
  return o;
}

TEST_F(CaptureLoopTest, DecimatesRenumbersAndKeepsRecordedTimes) {
  CaptureOptions o = flatOut();
  o.decimate = 3;
  o.stamp = "recorded";
  o.encoding.color = ColorEncoding::kRaw;
  CaptureLoop loop(node, source("counting:10"), o);
  EXPECT_EQ(run(loop), 0);
  ASSERT_EQ(r.frames.size(), 4u);  // source frames 0, 3, 6, 9
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(r.frames[i].seq, i);
    EXPECT_EQ(r.frames[i].utime, 5000000 + 3 * i * 33333);
    EXPECT_EQ(decodeFrame(r.frames[i]).depth.at<uint16_t>(0, 0), 100 + 3 * i);
  }
  EXPECT_EQ(loop.published(), 4);
  EXPECT_NE(loop.summary().find("published 4 frames"), std::string::npos) << loop.summary();
  ASSERT_FALSE(r.status.empty());
  EXPECT_EQ(r.status.back().state, +status_t::STATE_STOPPING);
}

TEST_F(CaptureLoopTest, MaxFramesAndPreloadedLoop) {
  CaptureOptions o = flatOut();
  o.max_frames = 5;
  o.preload = 2;
  SourceOptions s = source("counting:10");
  s.loop = true;
  CaptureLoop loop(node, s, o);
  EXPECT_EQ(run(loop), 0);
  ASSERT_EQ(r.frames.size(), 5u);
  const int expect[5] = {0, 1, 0, 1, 0};  // only the first 2 were preloaded
  for (int i = 0; i < 5; ++i) EXPECT_EQ(decodeFrame(r.frames[i]).depth.at<uint16_t>(0, 0), 100 + expect[i]) << i;
}

TEST_F(CaptureLoopTest, AFailingFileSourceEndsWithExitCode1) {
  CaptureLoop loop(node, source("counting:10!3"), flatOut());
  EXPECT_EQ(run(loop), 1);
  EXPECT_EQ(loop.published(), 3);
  EXPECT_EQ(r.frames.size(), 3u);
  EXPECT_THROW(CaptureLoop(node, source("counting:x"), flatOut()), std::exception);
}

TEST_F(CaptureLoopTest, AnAbsentDeviceFailsUnlessWaitedFor) {
  CaptureOptions o;
  try {
    CaptureLoop loop(node, source("live:1,1000"), o);
    FAIL() << "an absent device without --wait-for-device must fail";
  } catch (const SourceError& e) {
    EXPECT_TRUE(e.live());
    EXPECT_NE(std::string(e.what()).find("no device"), std::string::npos);
  }
  g_live_opens = 0;
  o.wait_for_device = true;
  o.retry_period = 0.05;
  o.max_frames = 3;
  CaptureLoop loop(node, source("live:2,1000"), o);  // absent twice, then there
  EXPECT_EQ(run(loop), 0);
  EXPECT_EQ(loop.published(), 3);
  EXPECT_EQ(loop.reconnects(), 1);
  EXPECT_EQ(g_live_opens.load(), 3);
  EXPECT_EQ(r.frames.size(), 3u);
  EXPECT_NE(node.counters().last_error.find("no device"), std::string::npos) << node.counters().last_error;
}

TEST_F(CaptureLoopTest, ALostDeviceIsReopenedWithDegradedStatus) {
  CaptureOptions o;
  o.retry_period = 0.05;
  o.max_frames = 5;
  CaptureLoop loop(node, source("live:0,3"), o);  // 3 frames per open
  EXPECT_EQ(run(loop), 0);
  EXPECT_EQ(loop.published(), 5);
  EXPECT_EQ(loop.reconnects(), 1);
  ASSERT_EQ(r.frames.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(r.frames[i].seq, i);  // numbered on across the reconnect
  int degraded = 0;
  for (const status_t& s : r.status) degraded += s.state == status_t::STATE_DEGRADED;
  EXPECT_GE(degraded, 1);
  EXPECT_NE(loop.summary().find("reconnects 1"), std::string::npos) << loop.summary();
}

}  // namespace

// The OpenNI2 code path without hardware: OpenNI2's DummyDevice driver (URI
// "Dummy") streams 320x240 depth and RGB at 30 fps: a top row at 2000 mm and a
// small disc whose centre moves one pixel right and down per frame. The disc
// tells consecutive frames from dropped ones.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "rgbd/capture/sources.hpp"
#include "test_support.hpp"

using namespace rgbd;
using namespace rgbd::capture;
using rgbd::test::TempDir;

namespace {

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const SourceError& e) {
    return e.what();
  }
  return "";
}

// Centroid of the Dummy disc (depth near 1000 mm), or (-1,-1) when it touches the border.
cv::Point2d discCentre(const cv::Mat& depth) {
  double su = 0, sv = 0;
  int n = 0;
  for (int v = 1; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const uint16_t d = depth.at<uint16_t>(v, u);
      if (d > 0 && d < 1500) {
        su += u;
        sv += v;
        ++n;
      }
    }
  if (n == 0) return {-1, -1};
  const cv::Point2d c(su / n, sv / n);
  if (c.x < 10 || c.y < 10 || c.x > depth.cols - 11 || c.y > depth.rows - 11) return {-1, -1};
  return c;
}

void expectDummyFrame(const RgbdFrame& f) {
  ASSERT_EQ(f.depth.size(), cv::Size(320, 240));
  ASSERT_EQ(f.color.size(), cv::Size(320, 240));
  for (int u = 0; u < 320; u += 37) EXPECT_EQ(f.depth.at<uint16_t>(0, u), 2000) << u;
  EXPECT_EQ(f.color.at<cv::Vec3b>(0, 0)[2], 255);  // the driver sets pixel 0's blue
  // No field of view from Dummy: the configured 640x480 intrinsics, halved.
  EXPECT_DOUBLE_EQ(f.camera.fx, 262.5);
  EXPECT_DOUBLE_EQ(f.camera.cx, 159.5);
}

// Reads `n` frames and returns the disc steps between consecutive ones (1 = none lost).
std::vector<int> readSteps(FrameSource& s, int n, std::vector<RgbdFrame>* frames = nullptr) {
  std::vector<int> steps;
  cv::Point2d last(-1, -1);
  RgbdFrame f;
  for (int i = 0; i < n; ++i) {
    if (!s.next(f)) break;
    if (frames) frames->push_back(f);
    const cv::Point2d c = discCentre(f.depth);
    if (c.x >= 0 && last.x >= 0) {
      EXPECT_NEAR(c.x - last.x, c.y - last.y, 1e-9) << "disc moved off the diagonal";
      steps.push_back(static_cast<int>(std::lround(c.x - last.x)));
    }
    last = c;
  }
  return steps;
}

}  // namespace

TEST(OpenNI2Dummy, CapturesFramesAndShutsDownCleanly) {
  // Three sessions in one process: each one ends with OpenNI::shutdown, which
  // used to segfault while the driver's stream threads were still running.
  for (int session = 0; session < 3; ++session) {
    SourceOptions o;
    OpenNI2Source source("Dummy", o);
    EXPECT_TRUE(source.live());
    EXPECT_EQ(source.name(), "openni2:Dummy");
    RgbdFrame f;
    int64_t last_utime = 0;
    for (int i = 0; i < 8; ++i) {
      ASSERT_TRUE(source.next(f));
      expectDummyFrame(f);
      EXPECT_EQ(f.seq, i);
      if (i > 0) {
        EXPECT_GT(f.utime, last_utime);
      }
      last_utime = f.utime;
    }
  }
}

TEST(OpenNI2Dummy, DepthAndColourArePairedFrameByFrame) {
  SourceOptions o;
  OpenNI2Source source("Dummy", o);
  // Each stream numbers its frames from 1 when started. Frame k: the depth disc is
  // at (k-1, k-1); the colour disc at (160 - 3(k-1), 120 + (k-1)) until it bounces
  // (k < 50). So a depth frame and the colour frame it is paired with must agree on k.
  std::vector<RgbdFrame> frames;
  const std::vector<int> steps = readSteps(source, 40, &frames);
  ASSERT_GT(steps.size(), 10u);
  int checked = 0;
  for (const RgbdFrame& f : frames) {
    const cv::Point2d d = discCentre(f.depth);
    if (d.x < 0) continue;
    cv::Mat any;
    cv::cvtColor(f.color, any, cv::COLOR_RGB2GRAY);
    any.at<uint8_t>(0, 0) = 0;  // the driver's marker pixel
    const cv::Moments m = cv::moments(any > 0, true);
    ASSERT_GT(m.m00, 0);
    const cv::Point2d c(m.m10 / m.m00, m.m01 / m.m00);
    const double k = d.x + 1;
    if (k >= 50) break;
    EXPECT_NEAR(c.x, 160 - 3 * (k - 1), 0.01) << "colour of another frame, k=" << k;
    EXPECT_NEAR(c.y, 120 + (k - 1), 0.01) << "colour of another frame, k=" << k;
    ++checked;
  }
  EXPECT_GT(checked, 10);
  int64_t lost = 0;
  for (int s : steps) {
    EXPECT_GE(s, 1);
    lost += s - 1;
  }
  EXPECT_LE(lost, source.skipped()) << "frames lost without being counted";
}

TEST(OpenNI2Oni, RecordingWithoutCroppingPlaysEveryFrame) {
  TempDir dir;
  const std::string path = dir.str() + "/dummy.oni";
  recordOpenNI2("Dummy", path, 45, /*make_playable=*/false);
  // What openni::Recorder writes for Dummy: no xnCropping, which OpenNI 2.2's player needs.
  EXPECT_FALSE(oniHasCropping(path));
  SourceOptions o;
  o.realtime = false;
  {
    OpenNI2Source source(path, o);  // plays a patched copy
    EXPECT_FALSE(source.live());
    EXPECT_GE(source.recordedFrames(), 45);
    std::vector<RgbdFrame> frames;
    const std::vector<int> steps = readSteps(source, 1000, &frames);
    EXPECT_EQ(static_cast<int>(frames.size()), source.recordedFrames());
    ASSERT_GT(steps.size(), 20u);
    for (int s : steps) EXPECT_EQ(s, 1) << "a frame was lost in playback";
    for (const RgbdFrame& f : frames) expectDummyFrame(f);
    // Recorded pace: the Recorder's timestamps are 33 ms apart.
    EXPECT_NEAR((frames.back().utime - frames.front().utime) / double(frames.size() - 1), 33000.0, 1000.0);
  }
  EXPECT_FALSE(oniHasCropping(path)) << "the original must stay untouched";
  EXPECT_EQ(addOniCropping(path), 2);  // depth and colour nodes
  EXPECT_TRUE(oniHasCropping(path));
  EXPECT_EQ(addOniCropping(path), 0);
  OpenNI2Source again(path, o);
  EXPECT_EQ(static_cast<int>(readSteps(again, 1000).size()) + 1 >= 20, true);
}

TEST(OpenNI2Oni, RealtimePlaybackAndLoop) {
  TempDir dir;
  const std::string path = dir.str() + "/dummy.oni";
  recordOpenNI2("Dummy", path, 12);
  EXPECT_TRUE(oniHasCropping(path));
  {
    SourceOptions o;  // realtime (recorded speed), no loop: ends
    OpenNI2Source source(path, o);
    RgbdFrame f;
    int n = 0;
    int64_t previous = -1;
    const auto start = std::chrono::steady_clock::now();
    while (source.next(f)) {
      EXPECT_GT(f.utime, previous) << "frame " << n << " delivered twice or out of order";
      previous = f.utime;
      ++n;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Real-time playback keeps the recorded pace (33 ms a frame), so it is never faster than the
    // recording; a frame the reader is late for is skipped, which a loaded machine makes happen
    // (3 of 17 with the 2 cores busy), so the count is bounded above only.
    EXPECT_GE(seconds, 0.8 * 0.033 * (source.recordedFrames() - 1));
    EXPECT_LE(n, source.recordedFrames());
    EXPECT_GE(n, 1);
  }
  SourceOptions o;
  o.realtime = false;
  o.loop = true;
  OpenNI2Source source(path, o);
  RgbdFrame f;
  int64_t last = 0;
  for (int i = 0; i < 3 * source.recordedFrames() + 2; ++i) {
    ASSERT_TRUE(source.next(f)) << i;
    EXPECT_EQ(f.seq, i);
    EXPECT_GT(f.utime, last) << "capture times must keep increasing across loops";
    last = f.utime;
  }
}

TEST(OpenNI2BadInput, AbsentDeviceMissingFileNotAnOni) {
  SourceOptions o;
  std::string e = errorOf([&] { OpenNI2Source("NoSuchDevice", o); });
  EXPECT_NE(e.find("cannot open device 'NoSuchDevice'"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  o.uri = "oni:/nonexistent/rec.oni";
  e = errorOf([&] { openSource(o); });
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;
  TempDir dir;
  std::ofstream(dir.str() + "/bogus.oni") << "hello";
  o.uri = dir.str() + "/bogus.oni";
  e = errorOf([&] { openSource(o); });
  EXPECT_NE(e.find("not an ONI recording"), std::string::npos) << e;
  o.uri = "openni2:";
  e = errorOf([&] { openSource(o); });
  if (e.empty()) GTEST_SKIP() << "an OpenNI2 device is plugged in";
  EXPECT_NE(e.find("no OpenNI2 device found"), std::string::npos) << e;
}

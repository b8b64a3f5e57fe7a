// The programs end to end: rgbd-import writes real frames into an LCM log,
// rgbd-export writes the log back as a TUM folder; pixels must survive exactly
// (raw colour, zlib depth) or within a stated tolerance (JPEG). The node is run
// against LCM's file provider (and once over udpm in a private network).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <fstream>
#include <opencv2/imgproc.hpp>

#include "rgbd/capture/sources.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/sequence_folder.hpp"
#include "rgbd/status_t.hpp"
#include "test_support.hpp"

using namespace rgbd;
using namespace rgbd::capture;
using rgbd::test::binDir;
using rgbd::test::runShell;
using rgbd::test::TempDir;

namespace {

struct LogContents {
  std::vector<frame_t> frames;
  std::vector<int64_t> event_times;
  std::vector<status_t> status;
};

LogContents readLog(const std::string& path, const std::string& channel = "RGBD_FRAME") {
  LogContents out;
  lcm::LogFile log(path, "r");
  EXPECT_TRUE(log.good()) << path;
  if (!log.good()) return out;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel == channel) {
      frame_t msg;
      EXPECT_EQ(decodeAndValidate(ev->data, ev->datalen, msg), "");
      out.frames.push_back(msg);
      out.event_times.push_back(ev->timestamp);
    } else if (ev->channel == "RGBD_STATUS") {
      status_t s;
      if (s.decode(ev->data, 0, ev->datalen) > 0) out.status.push_back(s);
    }
  }
  return out;
}

std::string q(const std::string& s) { return "'" + s + "'"; }

std::vector<RgbdFrame> readAll(const std::string& uri, double depth_scale = 1000.0) {
  SourceOptions o;
  o.uri = uri;
  o.depth_units_per_metre = depth_scale;
  auto s = openSource(o);
  std::vector<RgbdFrame> frames;
  RgbdFrame f;
  while (s->next(f)) frames.push_back(f);
  return frames;
}

struct Case {
  std::string name, uri;
  double depth_scale;
};

std::vector<Case> realCases() {
  std::vector<Case> cases;
  const std::string tc = rgbd::test::sharedDataFile("tum/TUM_color.png");
  const std::string td = rgbd::test::sharedDataFile("tum/TUM_depth.png");
  if (!tc.empty() && !td.empty()) cases.push_back({"tum", "pair:" + tc + "," + td, 5000.0});
  const std::string nc = rgbd::test::sharedDataFile("nyu/NYU_color.ppm");
  const std::string nd = rgbd::test::sharedDataFile("nyu/NYU_depth.pgm");
  if (!nc.empty() && !nd.empty()) cases.push_back({"nyu", "nyu:" + nc + "," + nd, 1000.0});
  const std::string tiff = rgbd::test::sharedDataFile("pcl/grabber_sequences/tiff");
  if (!tiff.empty()) cases.push_back({"tiff", "pairs:" + tiff, 1000.0});
  const std::string pcd = rgbd::test::sharedDataFile("pcl/milk_cartoon_all_small_clorox.pcd");
  if (!pcd.empty()) cases.push_back({"pcd", "pcd:" + pcd, 1000.0});
  return cases;
}

}  // namespace

TEST(ImportExport, RawRoundTripIsExact) {
  const auto cases = realCases();
  if (cases.size() < 4) GTEST_SKIP() << "shared data is (partly) absent in " << rgbd::test::sharedDataDir();
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir dir;
    const std::string log = dir.str() + "/x.lcmlog", seq = dir.str() + "/seq";
    auto r = runShell(binDir() + "/rgbd-import --source " + q(c.uri) + " --depth-scale " + std::to_string(c.depth_scale) +
                      " -o " + q(log));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::vector<RgbdFrame> truth = readAll(c.uri, c.depth_scale);
    const LogContents contents = readLog(log);
    ASSERT_EQ(contents.frames.size(), truth.size());
    for (size_t i = 0; i < truth.size(); ++i) {
      EXPECT_EQ(contents.frames[i].seq, static_cast<int64_t>(i));
      EXPECT_EQ(contents.frames[i].color_encoding, +frame_t::COLOR_RGB8);
      EXPECT_EQ(contents.frames[i].depth_encoding, +frame_t::DEPTH_U16_MM_ZSTD);
      if (c.name == "tiff") {
        EXPECT_EQ(contents.event_times[i], truth[i].utime) << "event time = capture time";
      }
    }
    r = runShell(binDir() + "/rgbd-export -i " + q(log) + " -o " + q(seq) + " --depth-scale 1000");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const SequenceFolder folder = SequenceFolder::open(seq);
    ASSERT_EQ(folder.size(), truth.size());
    for (size_t i = 0; i < truth.size(); ++i) {
      const RgbdFrame back = folder.load(i);
      EXPECT_EQ(cv::norm(back.depth, truth[i].depth, cv::NORM_INF), 0.0) << "depth changed, frame " << i;
      EXPECT_EQ(cv::norm(back.color, truth[i].color, cv::NORM_INF), 0.0) << "colour changed, frame " << i;
      EXPECT_NEAR(back.camera.fx, truth[i].camera.fx, 1e-3);
      EXPECT_NEAR(folder.timestamp(i), contents.frames[i].utime / 1e6, 2e-6) << "capture time kept";
    }
  }
}

TEST(ImportExport, TumScaleRoundTripKeepsMillimetres) {
  // The TUM layout's own depth scale (5000 per metre = 5 per mm) holds mm exactly too.
  const auto cases = realCases();
  if (cases.empty()) GTEST_SKIP() << "shared data absent";
  const Case& c = cases.front();
  TempDir dir;
  ASSERT_EQ(runShell(binDir() + "/rgbd-import -s " + q(c.uri) + " --depth-scale " + std::to_string(c.depth_scale) +
                     " -o " + dir.str() + "/x.lcmlog").exit_code, 0);
  ASSERT_EQ(runShell(binDir() + "/rgbd-export -i " + dir.str() + "/x.lcmlog -o " + dir.str() + "/seq").exit_code, 0);
  const RgbdFrame back = SequenceFolder::open(dir.str() + "/seq").load(0);
  EXPECT_EQ(cv::norm(back.depth, readAll(c.uri, c.depth_scale)[0].depth, cv::NORM_INF), 0.0);
}

TEST(ImportExport, JpegRoundTripWithinTolerance) {
  RGBD_REQUIRE_SHARED_DATA(tc, "tum/TUM_color.png");
  RGBD_REQUIRE_SHARED_DATA(td, "tum/TUM_depth.png");
  const std::string uri = "pair:" + tc + "," + td;
  TempDir dir;
  auto r = runShell(binDir() + "/rgbd-import -s " + q(uri) + " --depth-scale 5000 --color-encoding jpeg --jpeg-quality 90 --fx 500 --cy 250 -o " +
                    dir.str() + "/j.lcmlog");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(runShell(binDir() + "/rgbd-export -i " + dir.str() + "/j.lcmlog -o " + dir.str() + "/seq").exit_code, 0);
  const RgbdFrame truth = readAll(uri, 5000.0)[0];
  const RgbdFrame back = SequenceFolder::open(dir.str() + "/seq").load(0);
  EXPECT_EQ(cv::norm(back.depth, truth.depth, cv::NORM_INF), 0.0) << "depth stays lossless";
  // Given intrinsics: fy follows fx, cx defaults to the grid centre.
  EXPECT_DOUBLE_EQ(back.camera.fx, 500.0);
  EXPECT_DOUBLE_EQ(back.camera.fy, 500.0);
  EXPECT_DOUBLE_EQ(back.camera.cx, 319.5);
  EXPECT_DOUBLE_EQ(back.camera.cy, 250.0);
  cv::Mat diff;
  cv::absdiff(back.color, truth.color, diff);
  const cv::Scalar mean = cv::mean(diff);
  const cv::Mat big = diff.reshape(1) > 24;
  const double big_fraction = cv::countNonZero(big) / double(diff.total() * 3);
  std::printf("JPEG 90 round trip: mean abs error R %.2f G %.2f B %.2f, samples off by > 24: %.3f%%\n", mean[0], mean[1],
              mean[2], 100.0 * big_fraction);
  // Stated tolerance at quality 90 (4:2:0 chroma): mean absolute error <= 6 per channel, 99% of samples within 24.
  for (int ch = 0; ch < 3; ++ch) EXPECT_LE(mean[ch], 6.0) << "channel " << ch;
  EXPECT_LE(big_fraction, 0.01) << "too many large errors";
}

TEST(Node, DummyDeviceIntoAFileLog) {
  TempDir dir;
  const std::string log = dir.str() + "/node.lcmlog";
  auto r = runShell(binDir() + "/kinect-capture --source openni2:Dummy --max-frames 20 --status-period 0.2 --lcm-url " +
                    q("file://" + log + "?mode=w"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("published 20 frames"), std::string::npos) << r.output;
  const LogContents c = readLog(log);
  ASSERT_EQ(c.frames.size(), 20u);
  for (size_t i = 0; i < c.frames.size(); ++i) {
    const frame_t& m = c.frames[i];
    EXPECT_EQ(m.seq, static_cast<int64_t>(i));
    EXPECT_EQ(m.width, 320);
    EXPECT_EQ(m.source, "openni2:Dummy");
    EXPECT_EQ(m.color_encoding, +frame_t::COLOR_JPEG);
    EXPECT_EQ(m.depth_encoding, +frame_t::DEPTH_U16_MM_ZSTD);
    EXPECT_DOUBLE_EQ(m.camera.fx, 262.5);
    if (i > 0) {
      EXPECT_GT(m.utime, c.frames[i - 1].utime);
    }
  }
  const RgbdFrame f = decodeFrame(c.frames.back());
  EXPECT_EQ(f.depth.at<uint16_t>(0, 100), 2000);
}

TEST(Node, FileSourceLoopDecimateAndRawEncoding) {
  RGBD_REQUIRE_SHARED_DATA(tiff, "pcl/grabber_sequences/tiff");
  TempDir dir;
  const std::string log = dir.str() + "/node.lcmlog";
  auto r = runShell(binDir() + "/kinect-capture -s pairs:" + tiff + " --loop --decimate 2 --speed 0 --max-frames 4 " +
                    "--color-encoding raw --depth-encoding raw --channel CAM_A --lcm-url " + q("file://" + log + "?mode=w"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LogContents c = readLog(log, "CAM_A");
  ASSERT_EQ(c.frames.size(), 4u);
  const std::vector<RgbdFrame> truth = readAll("pairs:" + tiff);
  // Decimation 2 over a looped 3-frame list: source frames 0, 2, 4=1, 6=0.
  const int expect[4] = {0, 2, 1, 0};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.frames[i].seq, i);
    EXPECT_EQ(c.frames[i].color_encoding, +frame_t::COLOR_RGB8);
    const RgbdFrame f = decodeFrame(c.frames[i]);
    EXPECT_EQ(cv::norm(f.depth, truth[expect[i]].depth, cv::NORM_INF), 0.0) << i;
  }
}

TEST(Node, PreloadedLoopPacedByDetectionsGoesOnWhenNoneCome) {
  // --pace-by with no detector: the first --in-flight frames go out at once, every
  // later one after --pace-timeout; the frames are the preloaded ones, looped.
  RGBD_REQUIRE_SHARED_DATA(tiff, "pcl/grabber_sequences/tiff");
  TempDir dir;
  const std::string log = dir.str() + "/paced.lcmlog";
  auto r = runShell(binDir() + "/kinect-capture -s pairs:" + tiff + " --loop --preload 2 --speed 0 --max-frames 4 " +
                    "--pace-by RGBD_DETECTIONS --in-flight 2 --pace-timeout 0.1 --color-encoding raw --depth-encoding raw " +
                    "--channel CAM_P --lcm-url " + q("file://" + log + "?mode=w"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LogContents c = readLog(log, "CAM_P");
  ASSERT_EQ(c.frames.size(), 4u);
  const std::vector<RgbdFrame> truth = readAll("pairs:" + tiff);
  const int expect[4] = {0, 1, 0, 1};  // only the first 2 frames were preloaded
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.frames[i].seq, i);
    EXPECT_EQ(cv::norm(decodeFrame(c.frames[i]).depth, truth[expect[i]].depth, cv::NORM_INF), 0.0) << i;
  }
  EXPECT_NE(runShell(binDir() + "/kinect-capture -s openni2:Dummy --preload 0 --in-flight 0 --help").exit_code, 0);
}

TEST(Node, LostDeviceIsRetriedWithDegradedStatus) {
  if (freenectDeviceCount() > 0) GTEST_SKIP() << "a Kinect v1 is plugged in";
  TempDir dir;
  const std::string log = dir.str() + "/node.lcmlog";
  auto r = runShell(binDir() + "/kinect-capture -s freenect:0 --wait-for-device --retry-period 0.2 --status-period 0.2 " +
                    "--duration 1.5 --lcm-url " + q("file://" + log + "?mode=w"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LogContents c = readLog(log);
  EXPECT_TRUE(c.frames.empty());
  int degraded = 0;
  for (const status_t& s : c.status) {
    if (s.state == status_t::STATE_DEGRADED) {
      ++degraded;
      EXPECT_NE(s.last_error.find("no Kinect v1 found"), std::string::npos) << s.last_error;
      EXPECT_EQ(s.module, "kinect-capture");
    }
  }
  EXPECT_GE(degraded, 3) << "the status must say the sensor is being retried";
}

TEST(Node, BadInputGivesOneLineAndNonZeroExit) {
  TempDir dir;
  const std::string url = q("file://" + dir.str() + "/x.lcmlog?mode=w");
  auto r = runShell(binDir() + "/kinect-capture -s tum:/nonexistent/seq --lcm-url " + url + " 2>&1 | grep -v '\\[info\\]'");
  // (grep hides the exit code; run again for it)
  EXPECT_NE(r.output.find("/nonexistent/seq"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_NE(runShell(binDir() + "/kinect-capture -s tum:/nonexistent/seq --lcm-url " + url).exit_code, 0);
  r = runShell(binDir() + "/kinect-capture -s freenect: --lcm-url " + url);
  if (freenectDeviceCount() == 0) {
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("no Kinect v1 found"), std::string::npos) << r.output;
  }
  r = runShell(binDir() + "/kinect-capture -s openni2:NoSuchDevice --lcm-url " + url);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("cannot open device"), std::string::npos) << r.output;
  r = runShell(binDir() + "/kinect-capture --jpeg-quality 0 --lcm-url " + url);
  EXPECT_NE(r.exit_code, 0);
}

TEST(Tools, BadInput) {
  TempDir dir;
  auto r = runShell(binDir() + "/rgbd-import -s tum:/nonexistent -o " + dir.str() + "/x.lcmlog");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("rgbd-import: tum:/nonexistent"), std::string::npos) << r.output;
  r = runShell(binDir() + "/rgbd-import -s openni2:Dummy -o " + dir.str() + "/x.lcmlog");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("give --max-frames"), std::string::npos) << r.output;
  r = runShell(binDir() + "/rgbd-export -i /nonexistent.lcmlog -o " + dir.str() + "/seq");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  std::ofstream(dir.str() + "/junk.lcmlog") << "junk";
  r = runShell(binDir() + "/rgbd-export -i " + dir.str() + "/junk.lcmlog -o " + dir.str() + "/seq");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no valid frame"), std::string::npos) << r.output;
  r = runShell(binDir() + "/rgbd-import --help");
  EXPECT_EQ(r.exit_code, 0);
}

TEST(Tools, DummyToOniToLogToFolder) {
  // The OpenNI2 path offline: a Dummy recording imported frame by frame.
  TempDir dir;
  const std::string oni = dir.str() + "/d.oni";
  recordOpenNI2("Dummy", oni, 15);
  auto r = runShell(binDir() + "/rgbd-import -s " + oni + " -o " + dir.str() + "/d.lcmlog");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LogContents c = readLog(dir.str() + "/d.lcmlog");
  EXPECT_GE(c.frames.size(), 15u);
  for (size_t i = 1; i < c.frames.size(); ++i) EXPECT_NEAR(c.event_times[i] - c.event_times[i - 1], 33000, 1000);
  r = runShell(binDir() + "/rgbd-export -i " + dir.str() + "/d.lcmlog -o " + dir.str() + "/seq");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(SequenceFolder::open(dir.str() + "/seq").size(), c.frames.size());
}

TEST(Node, OverUdpmInAPrivateNetwork) {
  RGBD_REQUIRE_NETNS();
  TempDir dir;
  const std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
  const std::string log = dir.str() + "/net.lcmlog";
  auto r = rgbd::test::runInPrivateNetwork(
      "lcm-logger --lcm-url='" + url + "' -c RGBD_FRAME " + log + " >/dev/null 2>&1 & L=$!\nsleep 0.5\n" + binDir() +
      "/kinect-capture -s openni2:Dummy --max-frames 30 --lcm-url='" + url + "'\nrc=$?\nsleep 0.5\nkill -INT $L\nwait $L\nexit $rc");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const LogContents c = readLog(log);
  EXPECT_EQ(c.frames.size(), 30u) << "frames lost on loopback multicast";
  for (size_t i = 0; i < c.frames.size(); ++i) EXPECT_EQ(c.frames[i].seq, static_cast<int64_t>(i));
}

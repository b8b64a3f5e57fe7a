// The hog-detector node over real LCM. In-process over memq://, DetectorNode
// joins frames and segments by seq and utime and publishes exactly the
// detections the library computes; frames whose segments never arrive, and
// segments without a frame, give nothing. The program over udpm inside a
// private network namespace, replayed from a log at two speeds, gives the same.
#include <gtest/gtest.h>

#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/detector_node.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/segmentation.hpp"
#include "test_images.hpp"
#include "test_log.hpp"
#include "test_support.hpp"

namespace {

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

// Frames 0-3 with the prototype pasted at different places; segments for 0-2
// (3 never gets any) and for a frame that was never sent (99).
struct Scenario {
  std::string proto_path;
  std::vector<rgbd::frame_t> frames;
  std::vector<rgbd::segment_list_t> segments;
  rgbd::segment_list_t orphan;
};

cv::Rect pastedAt(int i) { return cv::Rect(80 + 120 * i, 96 + 40 * i, 96, 128); }

Scenario makeScenario(const std::string& dir) {
  Scenario sc;
  const cv::Mat proto_rgb = rgbd::detector_test::texturedImage({96, 128}, 11);
  cv::Mat proto_bgr;
  cv::cvtColor(proto_rgb, proto_bgr, cv::COLOR_RGB2BGR);
  sc.proto_path = dir + "/prototype.png";
  EXPECT_TRUE(cv::imwrite(sc.proto_path, proto_bgr));
  for (int i = 0; i < 4; ++i) {
    rgbd::RgbdFrame f;
    f.color = rgbd::detector_test::smoothBackground({640, 480});
    const cv::Rect at = pastedAt(i);
    proto_rgb.copyTo(f.color(at));
    f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1500));
    f.seq = i;
    f.utime = 1700000000000000 + i * 33333;
    f.source = "node_test";
    sc.frames.push_back(rgbd::encodeFrame(f, rgbd::FrameEncoding{}));
    rgbd::Segmentation s;
    s.seq = f.seq;
    s.utime = f.utime;
    s.frame_width = 640;
    s.frame_height = 480;
    rgbd::Segment seg;
    seg.id = 1;
    seg.bbox = at;
    seg.num_points = at.area();
    seg.radius = 0.2f;
    seg.centroid = Eigen::Vector3f(0.1f, 0.0f, 1.5f);
    s.segments.push_back(seg);
    s.labels = cv::Mat::zeros(480, 640, CV_16UC1);
    s.labels(at).setTo(1);
    sc.segments.push_back(rgbd::toMessage(s));
  }
  sc.orphan = sc.segments[0];
  sc.orphan.seq = 99;
  sc.orphan.utime = 1700000000000000 + 99 * 33333;
  return sc;
}

rgbd::DetectorParams reportParams() {
  rgbd::DetectorParams params;
  params.prototype_max_side = 0;
  params.methods = {rgbd::DetectionMethod::kMultiScale, rgbd::DetectionMethod::kSingleScale,
                    rgbd::DetectionMethod::kTargetScaling, rgbd::DetectionMethod::kImageOnly};
  return params;
}

// What the node published for frames 0-2 is what the library computes in-process.
void expectInProcessDetections(const std::map<int64_t, rgbd::detection_list_t>& got, const Scenario& sc,
                               const std::string& what) {
  rgbd::HogDetector reference(reportParams());
  reference.setPrototypes({rgbd::loadPrototype(sc.proto_path)});
  ASSERT_EQ(got.size(), 3u) << what;  // 3: no segments; 99: no frame
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(got.count(i)) << i;
    const rgbd::detection_list_t want =
        rgbd::toMessage(reference.detect(rgbd::decodeFrame(sc.frames[i]), rgbd::fromMessage(sc.segments[i])));
    const rgbd::detection_list_t& g = got.at(i);
    EXPECT_EQ(g.utime, sc.frames[i].utime);
    ASSERT_EQ(g.num_detections, want.num_detections) << what << " frame " << i;
    EXPECT_EQ(g.best, want.best);
    for (int k = 0; k < g.num_detections; ++k) {
      EXPECT_EQ(g.detections[k].score, want.detections[k].score);
      EXPECT_EQ(g.detections[k].method, want.detections[k].method);
      EXPECT_EQ(g.detections[k].box_x, want.detections[k].box_x);
      EXPECT_EQ(g.detections[k].box_y, want.detections[k].box_y);
    }
    // And the pasted prototype is what the first method (multi-scale) found.
    const auto& best = g.detections[g.best];
    EXPECT_EQ(best.box_x, pastedAt(i).x);
    EXPECT_EQ(best.box_y, pastedAt(i).y);
  }
}

template <class T>
void append(lcm::LogFile& log, const std::string& channel, const T& msg, int64_t& t_us, int64_t& n) {
  ASSERT_TRUE(rgbd::test::appendToLog(log, channel, msg, t_us, n++));
  t_us += 33333;
}

std::map<int64_t, rgbd::detection_list_t> readDetections(const std::string& path) {
  std::map<int64_t, rgbd::detection_list_t> out;
  lcm::LogFile log(path, "r");
  if (!log.good()) return out;
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent()) {
    if (e->channel != "RGBD_DETECTIONS") continue;
    rgbd::detection_list_t m;
    if (rgbd::decodeAndValidate(e->data, e->datalen, m).empty()) out[m.seq] = m;
  }
  return out;
}

rgbd::NodeOptions memq() {
  rgbd::NodeOptions o;
  o.module = "hog-detector";
  o.lcm_url = "memq://";
  o.status_period_s = 3600;
  return o;
}

void spin(rgbd::LcmNode& node) {
  for (int i = 0; i < 20; ++i) node.spinOnce(0);
}

TEST(DetectorNode, JoinsFramesAndSegmentsAndPublishesTheInProcessDetections) {
  rgbd::test::TempDir dir;
  const Scenario sc = makeScenario(dir.str());
  rgbd::LcmNode node(memq());
  rgbd::DetectorOptions detector_options;
  detector_options.params = reportParams();
  detector_options.methods = {"multi-scale", "single-scale", "target-scaling", "image-only"};
  detector_options.prototypes = {sc.proto_path};
  const auto detector = rgbd::makeDetector(detector_options);
  rgbd::DetectorNode detector_node(node, *detector, rgbd::DetectorNodeOptions{});
  std::map<int64_t, rgbd::detection_list_t> got;
  node.subscribe<rgbd::detection_list_t>(
      rgbd::kDetectionsChannel, [&](const rgbd::detection_list_t& d) { got[d.seq] = d; }, 30, false);

  // The order of the log of the program test below: segments after their frame,
  // one frame without segments, segments without a frame.
  auto pub = [&](const char* channel, const auto& msg) {
    node.lcm().publish(channel, &msg);
    spin(node);
  };
  pub(rgbd::kFrameChannel, sc.frames[0]);
  pub(rgbd::kFrameChannel, sc.frames[1]);
  pub(rgbd::kSegmentsChannel, sc.segments[0]);
  pub(rgbd::kFrameChannel, sc.frames[2]);
  pub(rgbd::kSegmentsChannel, sc.segments[1]);
  pub(rgbd::kSegmentsChannel, sc.segments[2]);
  pub(rgbd::kFrameChannel, sc.frames[3]);
  pub(rgbd::kSegmentsChannel, sc.orphan);
  expectInProcessDetections(got, sc, "memq");
  EXPECT_EQ(detector_node.joined(), 3);
  EXPECT_EQ(detector_node.published(), 3);
  EXPECT_EQ(detector_node.joiner().pendingFrames(), 1u);   // 3 waits for its segments
  EXPECT_EQ(detector_node.joiner().pendingOrphans(), 1u);  // 99 for its frame
  EXPECT_EQ(node.counters().dropped, 0);
  EXPECT_EQ(node.counters().rejected, 0);

  // Frame 1 again as frame 4 with a new capture time: segments of seq 4 with the
  // old capture time do not join it, those with its own do, and overtake frame 3.
  rgbd::frame_t again = sc.frames[1];
  again.seq = 4;
  again.utime = sc.frames[3].utime + 33333;
  pub(rgbd::kFrameChannel, again);
  rgbd::segment_list_t old_segments = sc.segments[1];
  old_segments.seq = 4;
  pub(rgbd::kSegmentsChannel, old_segments);
  EXPECT_EQ(detector_node.published(), 3);
  old_segments.utime = again.utime;
  pub(rgbd::kSegmentsChannel, old_segments);
  EXPECT_EQ(detector_node.published(), 4);
  EXPECT_EQ(detector_node.joiner().droppedFrames(), 1);
  EXPECT_EQ(node.counters().dropped, 1);

  // Malformed input is rejected by the node, not handled.
  const uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  node.lcm().publish(rgbd::kFrameChannel, junk, sizeof(junk));
  node.lcm().publish(rgbd::kSegmentsChannel, junk, sizeof(junk));
  spin(node);
  EXPECT_EQ(node.counters().rejected, 2);
  EXPECT_EQ(detector_node.published(), 4);
}

TEST(DetectorNode, MissingPrototypeIsAOneLineError) {
  rgbd::DetectorOptions o;
  o.params = reportParams();
  o.methods = {"multi-scale"};
  o.prototypes = {"/nonexistent/prototype.png"};
  try {
    rgbd::makeDetector(o);
    FAIL() << "no error";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/prototype.png"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(HogDetectorNode, ReplayAtAnySpeedGivesTheInProcessDetections) {
  RGBD_REQUIRE_NETNS();
  rgbd::test::TempDir dir;
  const Scenario sc = makeScenario(dir.str());
  const std::string in_log = dir.str() + "/in.lcmlog";
  {
    lcm::LogFile log(in_log, "w");
    ASSERT_TRUE(log.good());
    int64_t t = 1700000000000000, n = 0;
    append(log, "RGBD_FRAME", sc.frames[0], t, n);
    append(log, "RGBD_FRAME", sc.frames[1], t, n);
    append(log, "RGBD_SEGMENTS", sc.segments[0], t, n);
    append(log, "RGBD_FRAME", sc.frames[2], t, n);
    append(log, "RGBD_SEGMENTS", sc.segments[1], t, n);
    append(log, "RGBD_SEGMENTS", sc.segments[2], t, n);
    append(log, "RGBD_FRAME", sc.frames[3], t, n);
    append(log, "RGBD_SEGMENTS", sc.orphan, t, n);
  }

  const std::string bin = rgbd::test::binDir(), slow = dir.str() + "/x1.lcmlog", fast = dir.str() + "/x5.lcmlog";
  const rgbd::test::CommandResult r = rgbd::test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n" + bin + "/hog-detector --prototype " + sc.proto_path +
      " --prototype-max-side 0 --methods multi-scale,single-scale,target-scaling,image-only &\nD=$!\nsleep 1.5\n"
      "lcm-logger --quiet " + slow + " &\nL=$!\nsleep 0.5\nlcm-logplayer " + in_log + "\nsleep 1.5\nkill -INT $L\nwait $L\n"
      "lcm-logger --quiet " + fast + " &\nL=$!\nsleep 0.5\nlcm-logplayer -s 5 " + in_log +
      "\nsleep 1.5\nkill -INT $L\nwait $L\nkill -INT $D\nwait $D\necho detector-exit=$?\n");
  ASSERT_NE(r.output.find("detector-exit=0"), std::string::npos) << r.output;
  for (const std::string& log : {slow, fast}) expectInProcessDetections(readDetections(log), sc, log + "\n" + r.output);
}

}  // namespace

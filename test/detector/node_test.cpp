// The hog-detector node over real LCM (udpm inside a private network namespace):
// frames and segments replayed from a log at two speeds give exactly the
// detections the library computes in-process; frames whose segments never
// arrive, and segments without a frame, give nothing.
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
#include "rgbd/message_validation.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/segmentation.hpp"
#include "test_images.hpp"
#include "test_log.hpp"
#include "test_support.hpp"

namespace {

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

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

TEST(HogDetectorNode, ReplayAtAnySpeedGivesTheInProcessDetections) {
  RGBD_REQUIRE_NETNS();
  rgbd::test::TempDir dir;
  const cv::Mat proto_rgb = rgbd::detector_test::texturedImage({96, 128}, 11);
  cv::Mat proto_bgr;
  cv::cvtColor(proto_rgb, proto_bgr, cv::COLOR_RGB2BGR);
  const std::string proto_path = dir.str() + "/prototype.png";
  ASSERT_TRUE(cv::imwrite(proto_path, proto_bgr));

  // Frames 0-3 with the prototype pasted at different places; segments for 0-2
  // (3 never gets any) and for a frame that was never sent (99).
  std::vector<rgbd::frame_t> frames;
  std::vector<rgbd::segment_list_t> segments;
  for (int i = 0; i < 4; ++i) {
    rgbd::RgbdFrame f;
    f.color = rgbd::detector_test::smoothBackground({640, 480});
    const cv::Rect at(80 + 120 * i, 96 + 40 * i, 96, 128);
    proto_rgb.copyTo(f.color(at));
    f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1500));
    f.seq = i;
    f.utime = 1700000000000000 + i * 33333;
    f.source = "node_test";
    frames.push_back(rgbd::encodeFrame(f, rgbd::FrameEncoding{}));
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
    segments.push_back(rgbd::toMessage(s));
  }
  rgbd::segment_list_t orphan = segments[0];
  orphan.seq = 99;
  orphan.utime = 1700000000000000 + 99 * 33333;

  const std::string in_log = dir.str() + "/in.lcmlog";
  {
    lcm::LogFile log(in_log, "w");
    ASSERT_TRUE(log.good());
    int64_t t = 1700000000000000, n = 0;
    append(log, "RGBD_FRAME", frames[0], t, n);
    append(log, "RGBD_FRAME", frames[1], t, n);
    append(log, "RGBD_SEGMENTS", segments[0], t, n);
    append(log, "RGBD_FRAME", frames[2], t, n);
    append(log, "RGBD_SEGMENTS", segments[1], t, n);
    append(log, "RGBD_SEGMENTS", segments[2], t, n);
    append(log, "RGBD_FRAME", frames[3], t, n);
    append(log, "RGBD_SEGMENTS", orphan, t, n);
  }

  const std::string bin = rgbd::test::binDir(), slow = dir.str() + "/x1.lcmlog", fast = dir.str() + "/x5.lcmlog";
  const rgbd::test::CommandResult r = rgbd::test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n" + bin + "/hog-detector --prototype " + proto_path +
      " --prototype-max-side 0 --methods multi-scale,single-scale,target-scaling,image-only &\nD=$!\nsleep 1.5\n"
      "lcm-logger --quiet " + slow + " &\nL=$!\nsleep 0.5\nlcm-logplayer " + in_log + "\nsleep 1.5\nkill -INT $L\nwait $L\n"
      "lcm-logger --quiet " + fast + " &\nL=$!\nsleep 0.5\nlcm-logplayer -s 5 " + in_log +
      "\nsleep 1.5\nkill -INT $L\nwait $L\nkill -INT $D\nwait $D\necho detector-exit=$?\n");
  ASSERT_NE(r.output.find("detector-exit=0"), std::string::npos) << r.output;

  rgbd::DetectorParams params;
  params.prototype_max_side = 0;
  params.methods = {rgbd::DetectionMethod::kMultiScale, rgbd::DetectionMethod::kSingleScale,
                    rgbd::DetectionMethod::kTargetScaling, rgbd::DetectionMethod::kImageOnly};
  rgbd::HogDetector reference(params);
  reference.setPrototypes({rgbd::loadPrototype(proto_path)});
  for (const std::string& log : {slow, fast}) {
    const auto got = readDetections(log);
    ASSERT_EQ(got.size(), 3u) << log << "\n" << r.output;  // 3: no segments; 99: no frame
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(got.count(i)) << i;
      const rgbd::detection_list_t want =
          rgbd::toMessage(reference.detect(rgbd::decodeFrame(frames[i]), rgbd::fromMessage(segments[i])));
      const rgbd::detection_list_t& g = got.at(i);
      EXPECT_EQ(g.utime, frames[i].utime);
      ASSERT_EQ(g.num_detections, want.num_detections) << log << " frame " << i;
      EXPECT_EQ(g.best, want.best);
      for (int k = 0; k < g.num_detections; ++k) {
        EXPECT_EQ(g.detections[k].score, want.detections[k].score);
        EXPECT_EQ(g.detections[k].method, want.detections[k].method);
        EXPECT_EQ(g.detections[k].box_x, want.detections[k].box_x);
        EXPECT_EQ(g.detections[k].box_y, want.detections[k].box_y);
      }
      // And the pasted prototype is what the first method (image-only) found.
      const auto& best = g.detections[g.best];
      EXPECT_EQ(best.box_x, 80 + 120 * i);
      EXPECT_EQ(best.box_y, 96 + 40 * i);
    }
  }
}

}  // namespace

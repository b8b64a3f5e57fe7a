// DetectorNode with dnn-detector's evidence over memq://: a frame is decided with its evidence
// when the evidence comes (before or after the frame), without it when the network is not alive
// yet, when evidence of a later frame comes first (the network skipped it) or when its wait is
// over; and what it publishes is what the library computes with the same evidence.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <thread>

#include "rgbd/detection.hpp"
#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/detector_node.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/network_evidence.hpp"
#include "rgbd/segment_evidence_list_t.hpp"
#include "test_images.hpp"
#include "test_models.hpp"
#include "test_support.hpp"

namespace {

struct Frame {
  rgbd::frame_t frame;
  rgbd::segment_list_t segments;
  rgbd::segment_evidence_list_t evidence;
};

// Frame i: one segment on a blank part of the image, whose HOG alone stays under the threshold
// (z ~ 1, logit ~ -7 in networkModel); its evidence says backpack 0.5 and an embedding whose
// logit, 6.5, weighs 2: with it the segment is reported.
Frame makeFrame(int i) {
  rgbd::RgbdFrame f;
  f.color = rgbd::detector_test::smoothBackground({640, 480});
  const cv::Rect at(80 + 100 * i, 100, 96, 128);
  f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1500));
  f.seq = i;
  f.utime = 1700000000000000 + i * 33333;
  rgbd::Segmentation s;
  s.seq = f.seq;
  s.utime = f.utime;
  s.frame_width = 640;
  s.frame_height = 480;
  rgbd::Segment seg;
  seg.id = 1;
  seg.bbox = at;
  seg.num_points = at.area();
  seg.centroid = Eigen::Vector3f(0.1f, 0.0f, 1.5f);
  seg.extent = Eigen::Vector3f(0.3f, 0.2f, 0.1f);
  s.segments.push_back(seg);
  s.labels = cv::Mat::zeros(480, 640, CV_16UC1);
  s.labels(at).setTo(1);
  rgbd::NetworkEvidence e;
  e.seq = f.seq;
  e.utime = f.utime;
  e.features = "test-crops";
  e.num_segments = 1;
  rgbd::SegmentEvidence se;
  se.segment_id = 1;
  se.crop = {at.x - 10, at.y, 128, 128};
  se.backpack = 0.5f;
  se.embedding = {15.0f, 0.0f};
  e.segments.push_back(se);
  return {rgbd::encodeFrame(f, rgbd::FrameEncoding{}), rgbd::toMessage(s), rgbd::toMessage(e)};
}

// A whitened-hog detector (alone, as the node runs it) with networkModel, loaded from a file.
rgbd::DetectorParams networkDetectorParams(const rgbd::test::TempDir& dir) {
  rgbd::DetectorParams params;
  params.methods = {rgbd::DetectionMethod::kWhitenedHog};
  params.whitened_model = dir.str() + "/network_model.json";
  rgbd::whitened_test::networkModel().save(params.whitened_model);
  return params;
}

rgbd::NodeOptions memq() {
  rgbd::NodeOptions o;
  o.module = "hog-detector";
  o.lcm_url = "memq://";
  o.status_period_s = 3600;
  return o;
}

TEST(DetectorNode, DecidesWithTheNetworksEvidenceWhenItComes) {
  rgbd::test::TempDir dir;
  const rgbd::DetectorParams params = networkDetectorParams(dir);
  rgbd::HogDetector detector(params), reference(params);
  rgbd::HogDetector* det = &detector;
  rgbd::LcmNode node(memq());
  rgbd::DetectorNodeOptions options;
  options.evidence_wait_ms = 1000;  // the waits below end by events, not by the clock
  rgbd::DetectorNode dn(node, *det, options);
  std::map<int64_t, rgbd::detection_list_t> got;
  node.subscribe<rgbd::detection_list_t>(
      rgbd::kDetectionsChannel, [&](const rgbd::detection_list_t& d) { got[d.seq] = d; }, 30, false);
  auto pub = [&](const char* channel, const auto& msg) {
    node.lcm().publish(channel, &msg);
    for (int i = 0; i < 10; ++i) dn.spinOnce(0);
  };
  std::vector<Frame> f;
  for (int i = 0; i < 5; ++i) f.push_back(makeFrame(i));
  // The network has said nothing yet: frame 0 is decided at once, without evidence.
  pub(rgbd::kFrameChannel, f[0].frame);
  pub(rgbd::kSegmentsChannel, f[0].segments);
  EXPECT_EQ(dn.published(), 1);
  EXPECT_EQ(dn.publishedWithEvidence(), 0);
  // Evidence before its frame is joined: kept, and used when the frame joins.
  pub("RGBD_EVIDENCE", f[1].evidence);
  pub(rgbd::kFrameChannel, f[1].frame);
  pub(rgbd::kSegmentsChannel, f[1].segments);
  EXPECT_EQ(dn.published(), 2);
  EXPECT_EQ(dn.publishedWithEvidence(), 1);
  // The network is alive: frame 2 waits ...
  pub(rgbd::kFrameChannel, f[2].frame);
  pub(rgbd::kSegmentsChannel, f[2].segments);
  EXPECT_EQ(dn.published(), 2);
  // ... until evidence of frame 3 comes first: the network skipped 2, which goes out without.
  pub("RGBD_EVIDENCE", f[3].evidence);
  EXPECT_EQ(dn.published(), 3);
  EXPECT_EQ(dn.publishedWithEvidence(), 1);
  pub(rgbd::kFrameChannel, f[3].frame);
  pub(rgbd::kSegmentsChannel, f[3].segments);
  EXPECT_EQ(dn.published(), 4);
  EXPECT_EQ(dn.publishedWithEvidence(), 2);
  // What went out is what the library computes with (1, 3) and without (0, 2) the evidence.
  for (int i = 0; i < 4; ++i) {
    const bool with = i == 1 || i == 3;
    const rgbd::NetworkEvidence e = rgbd::fromMessage(f[i].evidence);
    const rgbd::DetectionList want =
        reference.detect(rgbd::decodeFrame(f[i].frame), rgbd::fromMessage(f[i].segments), with ? &e : nullptr);
    ASSERT_TRUE(got.count(i)) << i;
    ASSERT_EQ(got[i].num_detections, static_cast<int>(want.detections.size())) << i;
    for (size_t k = 0; k < want.detections.size(); ++k) EXPECT_EQ(got[i].detections[k].score, want.detections[k].score) << i;
  }
  // The evidence decides: the segment is reported with it (1, 3) and not without (0, 2).
  for (int i = 0; i < 4; ++i) EXPECT_EQ(got[i].best >= 0, i == 1 || i == 3) << i;
}

TEST(DetectorNode, AFrameWhoseEvidenceNeverComesGoesOutAfterItsWait) {
  rgbd::test::TempDir dir;
  rgbd::HogDetector detector(networkDetectorParams(dir));
  rgbd::LcmNode node(memq());
  rgbd::DetectorNodeOptions options;
  options.evidence_wait_ms = 30;
  rgbd::DetectorNode dn(node, detector, options);
  auto pub = [&](const char* channel, const auto& msg) {
    node.lcm().publish(channel, &msg);
    for (int i = 0; i < 10; ++i) dn.spinOnce(0);
  };
  const Frame a = makeFrame(0), b = makeFrame(1);
  pub("RGBD_EVIDENCE", a.evidence);  // the network is alive
  pub(rgbd::kFrameChannel, a.frame);
  pub(rgbd::kSegmentsChannel, a.segments);
  EXPECT_EQ(dn.publishedWithEvidence(), 1);
  pub(rgbd::kFrameChannel, b.frame);
  pub(rgbd::kSegmentsChannel, b.segments);
  EXPECT_EQ(dn.published(), 1);  // b waits for its evidence
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  dn.spinOnce(0);
  EXPECT_EQ(dn.published(), 2);
  EXPECT_EQ(dn.publishedWithEvidence(), 1);
  // Malformed evidence is rejected by the node, not handled.
  const uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  node.lcm().publish("RGBD_EVIDENCE", junk, sizeof(junk));
  dn.spinOnce(0);
  EXPECT_EQ(node.counters().rejected, 1);
}

}  // namespace

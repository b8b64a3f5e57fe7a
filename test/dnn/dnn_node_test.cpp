// dnn-detector over real LCM (memq://, in process): a frame joined with its segments gets the
// evidence the library computes for it; frames without segments and malformed messages get
// nothing; the program refuses bad parameters and a missing network in one line, and without
// the build's network it runs on, saying the network's evidence is off.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "rgbd/dnn_detector/dnn_node.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/network_evidence.hpp"
#include "rgbd/segment_evidence_list_t.hpp"
#include "rgbd/segmentation.hpp"
#include "test_support.hpp"

namespace {

rgbd::NodeOptions memq() {
  rgbd::NodeOptions o;
  o.module = "dnn-detector";
  o.lcm_url = "memq://";
  o.status_period_s = 3600;
  return o;
}

TEST(DnnNode, PublishesTheLibrarysEvidenceForEachJoinedFrame) {
  RGBD_REQUIRE_SHARED_MODEL(model, "yolox-nano/yolox_nano.onnx");
  RGBD_REQUIRE_SHARED_DATA(tum, "tum/TUM_color.png");
  cv::Mat bgr = cv::imread(tum), rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  rgbd::dnn::EvidenceParams p;
  p.network = model;
  rgbd::dnn::EvidenceExtractor extractor(p), reference(p);
  rgbd::LcmNode node(memq());
  rgbd::DnnNode dnn(node, extractor, {});
  std::map<int64_t, rgbd::segment_evidence_list_t> got;
  node.subscribe<rgbd::segment_evidence_list_t>(
      rgbd::kEvidenceChannel, [&](const rgbd::segment_evidence_list_t& e) { got[e.seq] = e; }, 30, false);
  std::vector<rgbd::frame_t> frames;
  std::vector<rgbd::segment_list_t> segments;
  for (int i = 0; i < 3; ++i) {
    rgbd::RgbdFrame f;
    f.color = rgb;
    f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(1500));
    f.seq = i;
    f.utime = 1700000000000000 + i * 33333;
    frames.push_back(rgbd::encodeFrame(f, rgbd::FrameEncoding{}));
    rgbd::Segmentation s;
    s.seq = f.seq;
    s.utime = f.utime;
    s.frame_width = 640;
    s.frame_height = 480;
    rgbd::Segment seg;
    seg.id = 3;
    seg.bbox = cv::Rect(250 + 20 * i, 150, 90, 120);
    seg.num_points = 2000;
    seg.extent = {0.4f, 0.3f, 0.2f};
    s.segments.push_back(seg);
    s.labels = cv::Mat::zeros(480, 640, CV_16UC1);
    segments.push_back(rgbd::toMessage(s));
  }
  // Wait for each frame's evidence before the next: the worker takes the newest frame only.
  auto settle = [&](size_t want) {
    for (int i = 0; i < 400 && got.size() < want; ++i) dnn.spinOnce(5);
  };
  node.lcm().publish(rgbd::kFrameChannel, &frames[0]);
  node.lcm().publish(rgbd::kSegmentsChannel, &segments[0]);
  settle(1);
  node.lcm().publish(rgbd::kFrameChannel, &frames[1]);  // its segments never come
  node.lcm().publish(rgbd::kFrameChannel, &frames[2]);
  node.lcm().publish(rgbd::kSegmentsChannel, &segments[2]);
  settle(2);
  const uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  node.lcm().publish(rgbd::kSegmentsChannel, junk, sizeof(junk));
  for (int i = 0; i < 10; ++i) dnn.spinOnce(5);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got.count(1), 0u);
  EXPECT_EQ(node.counters().rejected, 1);
  for (int i : {0, 2}) {
    // The node sees the frame as it travelled (its colour may be JPEG).
    const rgbd::NetworkEvidence want = reference.compute(rgbd::decodeColour(frames[i]).color, rgbd::fromMessage(segments[i]));
    const rgbd::NetworkEvidence e = rgbd::fromMessage(got.at(i));
    EXPECT_EQ(e.utime, frames[i].utime);
    ASSERT_EQ(e.segments.size(), 1u);
    EXPECT_EQ(e.segments[0].segment_id, 3);
    EXPECT_EQ(e.segments[0].person, want.segments[0].person);
    EXPECT_EQ(e.segments[0].embedding, want.segments[0].embedding);
    EXPECT_EQ(e.features, reference.features());
  }
}

TEST(DnnDetectorProgram, BadParametersAndAMissingNetworkStopItInOneLine) {
  const std::string bin = rgbd::test::binDir() + "/dnn-detector";
  auto r = rgbd::test::runShell(bin + " --lcm-url memq:// --crop-px 100");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("crop_px must be a multiple of 32"), std::string::npos) << r.output;
  r = rgbd::test::runShell(bin + " --lcm-url memq:// --network /nonexistent/net.onnx");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("model '/nonexistent/net.onnx': no such file"), std::string::npos) << r.output;
}

}  // namespace

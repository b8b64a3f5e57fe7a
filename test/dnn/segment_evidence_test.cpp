// EvidenceExtractor on a real frame: which segments it looks at, the square crops, and per
// segment the class scores and the pooled embedding, recomputed here from the network's own
// output for the same crop.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/dnn_detector/segment_evidence.hpp"
#include "test_support.hpp"

namespace {

using namespace rgbd::dnn;

cv::Mat tumRgb(const std::string& path) {
  cv::Mat bgr = cv::imread(path), rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

rgbd::Segment segment(int id, cv::Rect box, int points, float extent0) {
  rgbd::Segment s;
  s.id = id;
  s.bbox = box;
  s.num_points = points;
  s.extent = {extent0, extent0 / 2, extent0 / 4};
  return s;
}

TEST(EvidenceExtractor, CropsAreSquaresAroundTheBoxPaddedWithGrey) {
  EXPECT_EQ(cropSquare({100, 50, 40, 80}, 1.5, 32), cv::Rect(60, 30, 120, 120));
  EXPECT_EQ(cropSquare({10, 10, 10, 10}, 1.6, 32), cv::Rect(-1, -1, 32, 32));  // the smallest crop
  const cv::Mat img(20, 20, CV_8UC3, cv::Scalar(200, 10, 30));
  const cv::Mat crop = cutCrop(img, {-5, 10, 16, 16});
  ASSERT_EQ(crop.size(), cv::Size(16, 16));
  EXPECT_EQ(crop.at<cv::Vec3b>(0, 0), cv::Vec3b(114, 114, 114));     // left of the image
  EXPECT_EQ(crop.at<cv::Vec3b>(15, 10), cv::Vec3b(114, 114, 114));   // below it
  EXPECT_EQ(crop.at<cv::Vec3b>(5, 10), cv::Vec3b(200, 10, 30));      // inside
}

TEST(EvidenceExtractor, LooksAtBagSizedSegmentsFirstAndSkipsSmallOnes) {
  RGBD_REQUIRE_SHARED_MODEL(model, "yolox-nano/yolox_nano.onnx");
  RGBD_REQUIRE_SHARED_DATA(tum, "tum/TUM_color.png");
  EvidenceParams p;
  p.network = model;
  p.max_segments = 2;
  EvidenceExtractor ex(p);
  rgbd::Segmentation seg;
  seg.segments = {segment(1, {10, 10, 200, 200}, 5000, 2.0f),   // a wall: looked at last
                  segment(2, {300, 200, 60, 80}, 800, 0.35f),   // bag-sized
                  segment(3, {400, 100, 50, 50}, 60, 0.3f),     // too few points
                  segment(4, {500, 300, 8, 90}, 900, 0.3f),     // too thin
                  segment(5, {100, 300, 70, 60}, 700, 0.25f)};  // bag-sized
  const rgbd::NetworkEvidence e = ex.compute(tumRgb(tum), seg);
  EXPECT_EQ(e.num_segments, 5);
  ASSERT_EQ(e.segments.size(), 2u);
  EXPECT_EQ(e.segments[0].segment_id, 5);  // extents 0.25, 0.125: nearer a bag's 0.20, 0.145 than 0.35, 0.175
  EXPECT_EQ(e.segments[1].segment_id, 2);
  EXPECT_EQ(e.network, "yolox_nano.onnx");
  EXPECT_NE(e.features.find("crop128 context1.6"), std::string::npos) << e.features;
  EXPECT_GT(e.network_ms, 0.0);
}

// The scores and the embedding of a segment, from the network's output on the same crop.
TEST(EvidenceExtractor, ScoresAndEmbeddingAreTheNetworksOverTheSegmentsBox) {
  RGBD_REQUIRE_SHARED_MODEL(model, "yolox-nano/yolox_nano.onnx");
  RGBD_REQUIRE_SHARED_DATA(tum, "tum/TUM_color.png");
  const cv::Mat rgb = tumRgb(tum);
  EvidenceParams p;
  p.network = model;
  EvidenceExtractor ex(p);
  rgbd::Segmentation seg;
  const cv::Rect box(250, 150, 90, 120);  // part of TUM's office: a chair
  seg.segments = {segment(7, box, 3000, 0.5f)};
  const rgbd::NetworkEvidence e = ex.compute(rgb, seg);
  ASSERT_EQ(e.segments.size(), 1u);
  const rgbd::SegmentEvidence& s = e.segments[0];
  EXPECT_EQ(s.crop, cropSquare(box, 1.6, 32));
  // The network on the crop, as the extractor ran it.
  CocoNetwork net({model, 1});
  const CocoOutput out = net.run({cutCrop(rgb, s.crop)}, cv::Size(128, 128))[0];
  const double k = 128.0 / s.crop.width;
  const cv::Rect2f in_box(float((box.x - s.crop.x) * k), float((box.y - s.crop.y) * k), float(box.width * k),
                          float(box.height * k));
  float person = 0, backpack = 0;
  int overlapping = 0;
  for (const Anchor& a : out.anchors) {
    const float inter = (a.box & in_box).area();
    if (inter / (a.box.area() + in_box.area() - inter) < 0.3f) continue;
    ++overlapping;
    person = std::max(person, a.objectness * a.classes[0]);
    backpack = std::max(backpack, a.objectness * a.classes[24]);
  }
  EXPECT_GT(overlapping, 0);
  EXPECT_FLOAT_EQ(s.person, person);
  EXPECT_FLOAT_EQ(s.backpack, backpack);
  // Embedding: 64 means at stride 8, then 16, then 32, then the maxima at 16.
  ASSERT_EQ(s.embedding.size(), size_t(kEmbeddingLength));
  const cv::Mat& f16 = out.cls_features[1];
  double mean3 = 0, max3 = -1e30;
  int cells = 0;
  for (int y = 0; y < f16.size[1]; ++y)
    for (int x = 0; x < f16.size[2]; ++x)
      if (in_box.contains(cv::Point2f((x + 0.5f) * 16, (y + 0.5f) * 16))) {
        const float v = f16.ptr<float>(3)[y * f16.size[2] + x];
        mean3 += v, max3 = std::max<double>(max3, v), ++cells;
      }
  ASSERT_GT(cells, 1);
  EXPECT_NEAR(s.embedding[64 + 3], mean3 / cells, 1e-5);
  EXPECT_NEAR(s.embedding[192 + 3], max3, 1e-6);
}

TEST(EvidenceExtractor, BadParametersAndAMissingNetworkAreOneLineErrors) {
  EvidenceParams p;
  p.network = "/nonexistent/net.onnx";
  p.crop_px = 100;
  EXPECT_EQ(checkEvidenceParams(p), "crop_px must be a multiple of 32 in 32..640, got 100");
  EXPECT_THROW(EvidenceExtractor{p}, std::invalid_argument);
  p.crop_px = 128;
  p.max_segments = 0;
  EXPECT_NE(checkEvidenceParams(p).find("max_segments"), std::string::npos);
  p.max_segments = 8;
  try {
    EvidenceExtractor ex(p);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "model '/nonexistent/net.onnx': no such file");
  }
}

}  // namespace

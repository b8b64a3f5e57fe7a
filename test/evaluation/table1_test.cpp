// The report's measure and Table 1 bookkeeping, on hand-made detections.
#include <gtest/gtest.h>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/evaluation/table1.hpp"

namespace {

using rgbd::DetectionMethod;

rgbd::Detection det(DetectionMethod m, float score, cv::Rect box) {
  rgbd::Detection d;
  d.method = m;
  d.score = score;
  d.box = box;
  return d;
}

TEST(Evaluation, CentreInsideLabelledBox) {
  const std::vector<cv::Rect> labels{{100, 100, 50, 50}};
  EXPECT_TRUE(rgbd::centreInside({90, 90, 40, 40}, labels));    // centre (110, 110)
  EXPECT_FALSE(rgbd::centreInside({0, 0, 40, 40}, labels));
  EXPECT_FALSE(rgbd::centreInside({130, 130, 40, 40}, labels));  // centre (150, 150): just outside
  EXPECT_FALSE(rgbd::centreInside({100, 100, 10, 10}, {}));
}

TEST(Evaluation, AveragePrecision) {
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({{0.9f, true}, {0.8f, true}}, 2), 1.0);
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({{0.9f, false}, {0.8f, true}}, 1), 0.5);
  // Recall 0.5 at precision 1, then recall 1 at precision 2/3.
  EXPECT_NEAR(rgbd::averagePrecision({{0.9f, true}, {0.5f, false}, {0.4f, true}}, 2), 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({{0.9f, true}}, 2), 0.5);  // half the boxes never found
  EXPECT_DOUBLE_EQ(rgbd::averagePrecision({}, 0), 0.0);
}

TEST(Evaluation, Table1FractionsPerMethodAndSequence) {
  rgbd::Table1Builder b(rgbd::allMethods());
  const std::vector<cv::Rect> bag{{100, 100, 100, 100}};
  b.beginSequence("seq-a");
  for (int f = 0; f < 4; ++f) {
    rgbd::DetectionList l;
    // multi-scale right on 3 of 4 frames, image-only on 1, single-scale never, target scaling absent.
    l.detections.push_back(det(DetectionMethod::kMultiScale, 0.9f, f < 3 ? cv::Rect(120, 120, 40, 40) : cv::Rect(0, 0, 9, 9)));
    l.detections.push_back(det(DetectionMethod::kMultiScale, 0.5f, {300, 300, 40, 40}));
    l.detections.push_back(det(DetectionMethod::kImageOnly, 0.7f, f == 0 ? cv::Rect(130, 130, 20, 20) : cv::Rect(400, 0, 9, 9)));
    l.detections.push_back(det(DetectionMethod::kSingleScale, 0.6f, {0, 300, 20, 20}));
    b.addFrame(l, bag);
  }
  b.addFrame(rgbd::DetectionList{}, {});  // an unlabelled frame: counted, not scored
  b.beginSequence("seq-b");
  rgbd::DetectionList l;
  l.detections.push_back(det(DetectionMethod::kTargetScaling, 0.3f, {120, 120, 40, 40}));
  b.addFrame(l, bag);
  const rgbd::Table1 t = b.table();
  EXPECT_EQ(t.sequences, (std::vector<std::string>{"seq-a", "seq-b"}));
  EXPECT_DOUBLE_EQ(t.fraction.at("multi-scale").at("seq-a"), 0.75);
  EXPECT_DOUBLE_EQ(t.fraction.at("image-only").at("seq-a"), 0.25);
  EXPECT_DOUBLE_EQ(t.fraction.at("single-scale").at("seq-a"), 0.0);
  EXPECT_DOUBLE_EQ(t.fraction.at("target-scaling").at("seq-a"), 0.0);
  EXPECT_DOUBLE_EQ(t.fraction.at("target-scaling").at("seq-b"), 1.0);
  EXPECT_EQ(t.frames.at("seq-a"), 5);
  EXPECT_EQ(t.labelled_frames.at("seq-a"), 4);
  // multi-scale: true at 0.9 on frames 1-3 (precision 1, recall 0.75), the rest false.
  EXPECT_NEAR(t.ap.at("multi-scale").at("seq-a"), 0.75, 1e-9);

  const nlohmann::json j = t.toJson();
  EXPECT_EQ(j["sequences"][1], "seq-b");
  EXPECT_DOUBLE_EQ(j["methods"]["multi-scale"]["seq-a"].get<double>(), 0.75);
  EXPECT_TRUE(j["ap"].is_object());
  const std::string md = t.toMarkdown();
  EXPECT_NE(md.find("| multi-scale | 0.75 | 0.00 |"), std::string::npos) << md;
}

}  // namespace

// The forest combiner (segment_forest.hpp) on data where the answer is known, its text round
// trip, and its place in the whitened-hog model file.
#include <gtest/gtest.h>

#include <random>

#include "rgbd/hog_detector/segment_forest.hpp"
#include "rgbd/hog_detector/whitened.hpp"

namespace {

namespace w = rgbd::whitened;

// y = 1 when the first input exceeds 0.5; the second input is noise.
void stepData(int n, cv::Mat& x, cv::Mat& y, cv::Mat& wt) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  x.create(n, 2, CV_32F);
  y.create(n, 1, CV_32F);
  wt = cv::Mat::ones(n, 1, CV_32F);
  for (int i = 0; i < n; ++i) {
    x.at<float>(i, 0) = u(rng);
    x.at<float>(i, 1) = u(rng);
    y.at<float>(i) = x.at<float>(i, 0) > 0.5f ? 1.0f : 0.0f;
  }
}

TEST(SegmentForest, LearnsAStepAndIsDeterministic) {
  cv::Mat x, y, wt;
  stepData(400, x, y, wt);
  const w::ForestOptions o;
  const w::SegmentForest f = w::SegmentForest::train(x, y, wt, o);
  EXPECT_EQ(f.inputs(), 2);
  EXPECT_GT(f.predict({0.9f, 0.3f}), 0.9);
  EXPECT_LT(f.predict({0.1f, 0.7f}), 0.1);
  EXPECT_EQ(w::SegmentForest::train(x, y, wt, o).toText(), f.toText());
  EXPECT_THROW(f.predict({0.5f}), std::invalid_argument);
}

TEST(SegmentForest, WeightsMoveTheBoundary) {
  // Half the samples at 0.4 with target 1, half at 0.4 with target 0: the mean leaf is the
  // weighted share of ones, so weight 3 on the ones gives 0.75.
  cv::Mat x(200, 1, CV_32F, cv::Scalar(0.4f)), y(200, 1, CV_32F), wt(200, 1, CV_32F);
  for (int i = 0; i < 200; ++i) y.at<float>(i) = static_cast<float>(i % 2), wt.at<float>(i) = i % 2 ? 3.0f : 1.0f;
  const w::SegmentForest f = w::SegmentForest::train(x, y, wt, {});
  EXPECT_NEAR(f.predict({0.4f}), 0.75, 0.05);
}

TEST(SegmentForest, TextRoundTripAndRefusals) {
  cv::Mat x, y, wt;
  stepData(300, x, y, wt);
  const w::SegmentForest f = w::SegmentForest::train(x, y, wt, {});
  const w::SegmentForest back = w::SegmentForest::fromText(f.toText(), 2, "m.json");
  for (float v : {0.05f, 0.45f, 0.55f, 0.95f}) EXPECT_EQ(back.predict({v, 0.5f}), f.predict({v, 0.5f}));
  try {
    w::SegmentForest::fromText(f.toText(), 3, "m.json");
    ADD_FAILURE() << "a forest of 2 inputs was accepted for 3";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("m.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW(w::SegmentForest::fromText("not a forest", 2, "m.json"), std::runtime_error);
  EXPECT_THROW(w::SegmentForest::train(cv::Mat(), y, wt, {}), std::invalid_argument);
}

TEST(SegmentForest, InputsFollowTheTerms) {
  w::SegmentDescription d;
  d.z = 4;
  d.margin = 1.5;
  d.shape = {std::log(0.4), std::log(0.3), std::log(0.1), std::nan("")};
  d.points = 1000;
  d.depth_m = 2;
  d.radius_m = 0.3;
  d.lab = {30, 5, -5};
  d.aspect = 0.5;
  EXPECT_EQ(w::forestInput(w::kHogTerm, d), (std::vector<float>{4.0f, 1.5f}));
  EXPECT_EQ(w::forestInput(w::kColourTerm, d), (std::vector<float>{30.0f, 5.0f, -5.0f}));
  const std::vector<float> s = w::forestInput(w::kShapeTerm, d);
  ASSERT_EQ(s.size(), 9u);
  EXPECT_FLOAT_EQ(s[3], -1.0f);  // no support plane
  EXPECT_FLOAT_EQ(s[4], 0.0f);
  EXPECT_FLOAT_EQ(s[5], static_cast<float>(std::log(1000.0)));
  EXPECT_FLOAT_EQ(s[8], static_cast<float>(std::log(0.5)));
  EXPECT_EQ(w::forestInput(w::kAllTerms, d).size(), 14u);
}

}  // namespace

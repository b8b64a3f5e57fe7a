// The shared detection metrics on boxes whose answers are worked out by hand.
#include <gtest/gtest.h>

#include "rgbd/detection_metrics.hpp"

namespace {

using rgbd::FrameOutcome;

TEST(DetectionMetrics, BoxIou) {
  EXPECT_DOUBLE_EQ(rgbd::boxIou({10, 20, 30, 40}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(rgbd::boxIou({0, 0, 10, 10}, {5, 0, 10, 10}), 50.0 / 150.0);   // half overlaps
  EXPECT_DOUBLE_EQ(rgbd::boxIou({0, 0, 10, 10}, {0, 0, 20, 20}), 0.25);           // contained
  EXPECT_DOUBLE_EQ(rgbd::boxIou({0, 0, 10, 10}, {5, 5, 10, 10}), 25.0 / 175.0);   // corner
  EXPECT_DOUBLE_EQ(rgbd::boxIou({0, 0, 10, 10}, {10, 0, 10, 10}), 0.0);           // touching: max exclusive
  EXPECT_DOUBLE_EQ(rgbd::boxIou({0, 0, 10, 10}, {50, 50, 5, 5}), 0.0);
  EXPECT_DOUBLE_EQ(rgbd::boxIou({0, 0, 0, 0}, {0, 0, 0, 0}), 0.0);                // no area, no NaN
  EXPECT_DOUBLE_EQ(rgbd::boxIou({3, 4, 7, 9}, {5, 1, 6, 6}), rgbd::boxIou({5, 1, 6, 6}, {3, 4, 7, 9}));
}

TEST(DetectionMetrics, CentreInsideOneBoxIsHalfOpen) {
  const cv::Rect label(100, 100, 50, 50);                        // pixels 100..149
  EXPECT_TRUE(rgbd::centreInsideBox({90, 90, 40, 40}, label));     // centre (110, 110)
  EXPECT_TRUE(rgbd::centreInsideBox({80, 80, 40, 40}, label));     // centre (100, 100): min inclusive
  EXPECT_FALSE(rgbd::centreInsideBox({130, 130, 40, 40}, label));  // centre (150, 150): max exclusive
  EXPECT_TRUE(rgbd::centreInsideBox({129, 129, 41, 41}, label));   // centre (149.5, 149.5)
  EXPECT_FALSE(rgbd::centreInsideBox({99, 99, 1, 1}, label));      // centre (99.5, 99.5): not rounded up
  EXPECT_FALSE(rgbd::centreInsideBox({110, 0, 20, 20}, label));    // x inside, y above
  EXPECT_TRUE(rgbd::centreInsideBox({0, 0, 400, 400}, {190, 190, 20, 20}));  // a large box around a small label
}

TEST(DetectionMetrics, CentreInsideAnyBox) {
  const std::vector<cv::Rect> labels{{0, 0, 10, 10}, {100, 100, 50, 50}};
  EXPECT_TRUE(rgbd::centreInside({110, 110, 20, 20}, labels));  // the second box
  EXPECT_TRUE(rgbd::centreInside({2, 2, 4, 4}, labels));        // the first
  EXPECT_FALSE(rgbd::centreInside({40, 40, 20, 20}, labels));   // between them
  EXPECT_FALSE(rgbd::centreInside({110, 110, 20, 20}, {}));
}

TEST(DetectionMetrics, FrameOutcomes) {
  const std::vector<cv::Rect> bag{{100, 100, 50, 50}}, none;
  EXPECT_EQ(rgbd::classifyFrame(cv::Rect(110, 110, 20, 20), bag), FrameOutcome::kFound);
  EXPECT_EQ(rgbd::classifyFrame(cv::Rect(300, 300, 20, 20), bag), FrameOutcome::kFalsePositive);  // wrong place
  EXPECT_EQ(rgbd::classifyFrame(cv::Rect(110, 110, 20, 20), none), FrameOutcome::kFalsePositive);  // no bag there
  EXPECT_EQ(rgbd::classifyFrame(std::nullopt, bag), FrameOutcome::kMissed);
  EXPECT_EQ(rgbd::classifyFrame(std::nullopt, none), FrameOutcome::kCorrectRejection);
  // The centre decides, not the overlap: a box covering the bag with its centre outside is false.
  EXPECT_EQ(rgbd::classifyFrame(cv::Rect(100, 100, 200, 200), bag), FrameOutcome::kFalsePositive);
}

TEST(DetectionMetrics, OutcomeNames) {
  EXPECT_EQ(rgbd::outcomeName(FrameOutcome::kFound), "found");
  EXPECT_EQ(rgbd::outcomeName(FrameOutcome::kFalsePositive), "false_positive");
  EXPECT_EQ(rgbd::outcomeName(FrameOutcome::kMissed), "missed");
  EXPECT_EQ(rgbd::outcomeName(FrameOutcome::kCorrectRejection), "correct_rejection");
}

}  // namespace

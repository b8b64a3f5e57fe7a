// The real mOSD frames (Kinect, hand-labelled segments): the fast pipeline
// must reach the overlap it was tuned to, well above PCL's organized
// segmentation on the same frames (see modules/segmenter/README.md).
#include <gtest/gtest.h>

#include <filesystem>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/pcd_frame.hpp"
#include "rgbd/segmenter/segmentation_eval.hpp"
#include "convexity_setup.hpp"
#include "test_support.hpp"

/// Fast mode's score over the frames of the folder of `first` (mosd: 16 frames, 99 parts; mosd-learn: 21, 54).
rgbd::SegmentationScore scoreFrames(const rgbd::FrameSegmenterParams& params, const std::string& first, int frames_expected,
                                    int parts_expected) {
  const std::filesystem::path dir = std::filesystem::path(first).parent_path();
  rgbd::FrameSegmenter seg(params);
  rgbd::SegmentationScore total;
  int frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".pcd") continue;
    cv::Mat gt;
    const rgbd::RgbdFrame frame = rgbd::loadPcdFrame(e.path().string(), rgbd::kKinectPcd, &gt);
    EXPECT_FALSE(gt.empty()) << e.path();
    const rgbd::SegmentationScore s = rgbd::scoreSegmentation(rgbd::fullResolutionLabels(seg.compute(frame), frame.depth), gt);
    EXPECT_GT(s.weightedOverlap(), 0.5) << e.path();
    total += s;
    ++frames;
  }
  EXPECT_EQ(frames, frames_expected);
  EXPECT_EQ(total.gt_segments, parts_expected);
  return total;
}

rgbd::SegmentationScore scoreDevFrames(const rgbd::FrameSegmenterParams& params, const std::string& first) {
  return scoreFrames(params, first, 16, 99);
}

TEST(Mosd, FastModeReachesTheStatedOverlap) {
  RGBD_REQUIRE_SHARED_DATA(first, "mosd/test0.pcd");
  const rgbd::SegmentationScore total = scoreDevFrames(rgbd::FrameSegmenterParams::fromConfig(), first);
  // Measured 0.898 / 0.949 (merge); PCL organized 0.581 / 0.485, PCL LCCP 0.955 / 0.990.
  EXPECT_GE(total.weightedOverlap(), 0.85);
  EXPECT_GE(total.recall(), 0.90);
}

TEST(Mosd, ConvexitySetUpReachesTheStatedOverlap) {
  RGBD_REQUIRE_SHARED_DATA(first, "mosd/test0.pcd");
  const rgbd::SegmentationScore total = scoreDevFrames(rgbd::test::convexitySetUp(), first);
  EXPECT_GE(total.weightedOverlap(), 0.95);  // measured 0.956 (PCL LCCP 0.955)
  EXPECT_GE(total.recall(), 0.96);           // measured 0.970 (PCL LCCP 0.990)
  EXPECT_LE(total.over_segmented, 7);        // measured 6
}

TEST(Mosd, ConvexitySegmentationSetUpReachesTheStatedOverlap) {
  RGBD_REQUIRE_SHARED_DATA(first, "mosd/test0.pcd");
  const rgbd::SegmentationScore dev = scoreDevFrames(rgbd::test::convexitySegmentationSetUp(), first);
  EXPECT_GE(dev.weightedOverlap(), 0.958);  // measured 0.960
  EXPECT_GE(dev.recall(), 0.96);            // measured 0.970
  EXPECT_LE(dev.over_segmented, 6);         // measured 5
}

TEST(Mosd, ConvexitySegmentationSetUpOnTheLearnFrames) {
  RGBD_REQUIRE_SHARED_DATA(first, "mosd-learn/learn1.pcd");
  const rgbd::SegmentationScore total = scoreFrames(rgbd::test::convexitySegmentationSetUp(), first, 21, 54);
  EXPECT_GE(total.weightedOverlap(), 0.975);  // measured 0.981
  EXPECT_GE(total.recall(), 0.98);            // measured 1.000
}

TEST(Mosd, ConvexitySetUpOnTheLearnFrames) {
  RGBD_REQUIRE_SHARED_DATA(first, "mosd-learn/learn1.pcd");
  const rgbd::SegmentationScore total = scoreFrames(rgbd::test::convexitySetUp(), first, 21, 54);
  EXPECT_GE(total.weightedOverlap(), 0.975);  // measured 0.981 (PCL LCCP 0.975)
  EXPECT_GE(total.recall(), 0.98);            // measured 1.000 (PCL LCCP 1.000)
}

TEST(Mosd, UnorganizedTest43IsPutBackOnTheGrid) {
  RGBD_REQUIRE_SHARED_DATA(path, "mosd/test43.pcd");
  cv::Mat gt;
  const rgbd::RgbdFrame frame = rgbd::loadPcdFrame(path, rgbd::kKinectPcd, &gt);
  EXPECT_EQ(frame.depth.size(), cv::Size(640, 480));
  EXPECT_GT(cv::countNonZero(frame.depth), 150000);  // 170,986 points, a few share a pixel
  EXPECT_GT(cv::countNonZero(gt), 150000);
}

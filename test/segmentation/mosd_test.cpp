// The real mOSD frames (Kinect, hand-labelled segments): the fast pipeline
// must reach the overlap it was tuned to, well above PCL's organized
// segmentation on the same frames (see modules/segmenter/README.md).
#include <gtest/gtest.h>

#include <filesystem>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/pcd_frame.hpp"
#include "rgbd/segmenter/segmentation_eval.hpp"
#include "test_support.hpp"

/// Fast mode's score over the 16 frames of ../shared/data/mosd (empty when the data is absent).
rgbd::SegmentationScore scoreDevFrames(const rgbd::FrameSegmenterParams& params, const std::string& first) {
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
  EXPECT_EQ(frames, 16);
  EXPECT_EQ(total.gt_segments, 99);
  return total;
}

TEST(Mosd, FastModeReachesTheStatedOverlap) {
  RGBD_REQUIRE_SHARED_DATA(first, "mosd/test0.pcd");
  const rgbd::SegmentationScore total = scoreDevFrames(rgbd::FrameSegmenterParams::fromConfig(), first);
  // Measured 0.898 / 0.949 (merge), 0.945 / 0.949 (convexity + grid concavity); PCL organized 0.581 / 0.485, PCL LCCP 0.948 / 0.980.
  EXPECT_GE(total.weightedOverlap(), 0.85);
  EXPECT_GE(total.recall(), 0.90);
}

TEST(Mosd, ConvexitySetUpReachesTheStatedOverlap) {
  // The set-up the segmenter README gives for segmentation alone.
  RGBD_REQUIRE_SHARED_DATA(first, "mosd/test0.pcd");
  auto params = rgbd::FrameSegmenterParams::fromConfig();
  params.segmenter.convexity = true;
  params.segmenter.grid_concavity = 0.04;
  const rgbd::SegmentationScore total = scoreDevFrames(params, first);
  EXPECT_GE(total.weightedOverlap(), 0.93);  // measured 0.945
  EXPECT_GE(total.recall(), 0.94);           // measured 0.949
  EXPECT_LE(total.over_segmented, 6);        // measured 5
}

TEST(Mosd, UnorganizedTest43IsPutBackOnTheGrid) {
  RGBD_REQUIRE_SHARED_DATA(path, "mosd/test43.pcd");
  cv::Mat gt;
  const rgbd::RgbdFrame frame = rgbd::loadPcdFrame(path, rgbd::kKinectPcd, &gt);
  EXPECT_EQ(frame.depth.size(), cv::Size(640, 480));
  EXPECT_GT(cv::countNonZero(frame.depth), 150000);  // 170,986 points, a few share a pixel
  EXPECT_GT(cv::countNonZero(gt), 150000);
}

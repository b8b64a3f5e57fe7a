// fullResolutionLabels: a step-2 label grid brought back to the frame's pixels,
// guided by the frame's depth so that silhouettes fall where the depth jumps.
#include <gtest/gtest.h>

#include "rgbd/segmenter/segmenter.hpp"

namespace {

/// An 8 x 8 frame on a 4 x 4 label grid (step 2): object 1 in grid columns 0-1
/// at 1.0 m, background (label 0, e.g. a removed plane) in columns 2-3 at 1.5 m.
/// The frame's own depth puts the silhouette between pixel columns `edge - 1` and `edge`.
struct Case {
  rgbd::Segmentation seg;
  cv::Mat depth;
};

Case objectBeside(int edge) {
  Case c;
  c.seg.frame_width = c.seg.frame_height = 8;
  c.seg.label_step = 2;
  c.seg.labels = cv::Mat::zeros(4, 4, CV_16UC1);
  c.seg.labels.colRange(0, 2).setTo(1);
  c.depth = cv::Mat(8, 8, CV_16UC1, cv::Scalar(1500));
  c.depth.colRange(0, edge).setTo(1000);
  return c;
}

}  // namespace

TEST(LabelUpsampling, APixelBetweenGridPointsTakesTheLabelOfMatchingDepth) {
  // The grid samples pixel columns 0, 2, 4, 6; pixel column 3 lies between
  // grid columns 1 (object) and 2 (background) and its depth says which.
  for (int edge : {3, 4}) {
    const Case c = objectBeside(edge);
    const cv::Mat full = rgbd::fullResolutionLabels(c.seg, c.depth);
    ASSERT_EQ(full.size(), cv::Size(8, 8));
    for (int v = 0; v < 8; ++v) {
      SCOPED_TRACE("edge " + std::to_string(edge) + " row " + std::to_string(v));
      for (int u = 0; u < 8; ++u) EXPECT_EQ(full.at<uint16_t>(v, u), u < edge ? 1 : 0) << "column " << u;
    }
  }
}

TEST(LabelUpsampling, WithoutDepthEachGridLabelCoversItsBlock) {
  const Case c = objectBeside(3);
  const cv::Mat full = rgbd::fullResolutionLabels(c.seg);
  for (int u = 0; u < 8; ++u) EXPECT_EQ(full.at<uint16_t>(5, u), u < 4 ? 1 : 0) << "column " << u;
}

TEST(LabelUpsampling, PixelsWithoutDepthGetNoLabel) {
  Case c = objectBeside(4);
  c.depth.at<uint16_t>(2, 1) = 0;
  const cv::Mat full = rgbd::fullResolutionLabels(c.seg, c.depth);
  EXPECT_EQ(full.at<uint16_t>(2, 1), 0);
  EXPECT_EQ(full.at<uint16_t>(2, 0), 1);
}

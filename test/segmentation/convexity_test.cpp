// The convexity pass (LCCP's local convexity on the grid): a concave crease
// between two touching objects separates them even when colour cannot, and a
// convex crease (one box's two faces) does not split an object.
#include <gtest/gtest.h>

#include <map>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "synthetic_scene.hpp"

namespace {

/// Two boxes of one colour, the second set back so the first's right face
/// meets the second's front in a concave crease (both left of the camera, so
/// the right faces are seen).
rgbd::synthetic::SyntheticScene touchingBoxes() {
  const cv::Vec3b grey(120, 120, 120);
  return rgbd::synthetic::makeBoxScene({{{-0.50f, 0.15f, 1.00f}, {-0.30f, 0.40f, 1.20f}, grey},
                                        {{-0.30f, 0.10f, 1.10f}, {-0.05f, 0.40f, 1.30f}, grey}});
}

/// For each truth object (2, 3) the segment covering most of it and how much of it that is.
std::pair<int, double> bestCover(const cv::Mat& labels, const cv::Mat& truth, int object) {
  std::map<int, int> count;
  int total = 0;
  for (int r = 0; r < truth.rows; ++r)
    for (int c = 0; c < truth.cols; ++c)
      if (truth.at<uint16_t>(r, c) == object) {
        ++total;
        if (const int l = labels.at<uint16_t>(r, c)) ++count[l];
      }
  std::pair<int, double> best{0, 0.0};
  for (auto [l, n] : count)
    if (n > best.second * total) best = {l, double(n) / total};
  return best;
}

rgbd::Segmentation segmentWithConvexity(const rgbd::synthetic::SyntheticScene& scene, bool convexity) {
  auto params = rgbd::FrameSegmenterParams::fromConfig();
  params.segmenter.convexity = convexity;
  rgbd::FrameSegmenter segmenter(params);
  return segmenter.compute(scene.frame);
}

}  // namespace

TEST(Convexity, ConcaveCreaseSeparatesTouchingBoxesOfOneColour) {
  const auto scene = touchingBoxes();
  const rgbd::Segmentation seg = segmentWithConvexity(scene, true);
  const cv::Mat labels = rgbd::fullResolutionLabels(seg, scene.frame.depth);
  const auto a = bestCover(labels, scene.truth, 2), b = bestCover(labels, scene.truth, 3);
  EXPECT_NE(a.first, 0);
  EXPECT_NE(b.first, 0);
  EXPECT_NE(a.first, b.first) << "one segment spans both boxes";
  EXPECT_GT(a.second, 0.85);  // the front and right faces (a convex crease) in one segment
  EXPECT_GT(b.second, 0.85);
}

TEST(Convexity, ConvexCreaseKeepsABoxWhole) {
  // One box seen from the side and above: three faces meeting at convex creases, one segment.
  const auto scene = rgbd::synthetic::makeBoxScene({{{-0.45f, 0.15f, 1.0f}, {-0.20f, 0.40f, 1.25f}, {90, 160, 40}}});
  const rgbd::Segmentation seg = segmentWithConvexity(scene, true);
  ASSERT_EQ(seg.segments.size(), 1u);
  const auto a = bestCover(rgbd::fullResolutionLabels(seg, scene.frame.depth), scene.truth, 2);
  EXPECT_GT(a.second, 0.85);
}

TEST(Convexity, RejectsBadPatchParameters) {
  rgbd::SegmenterParams p;
  p.convex_patch = 1;
  EXPECT_NE(p.problem().find("convex_patch"), std::string::npos);
  p = rgbd::SegmenterParams();
  p.convex_tolerance = -1;
  EXPECT_NE(p.problem().find("convex_tolerance"), std::string::npos);
}

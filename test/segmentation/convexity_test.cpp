// The convexity pass (LCCP's local convexity on the grid): a concave crease
// between two touching objects separates them even when colour cannot, and a
// convex crease (one box's two faces) does not split an object.
#include <gtest/gtest.h>

#include <cmath>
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

rgbd::Segmentation segmentWithConvexity(const rgbd::synthetic::SyntheticScene& scene, bool convexity,
                                        double grid_concavity = 0.04) {
  auto params = rgbd::FrameSegmenterParams::fromConfig();
  params.segmenter.convexity = convexity;
  params.segmenter.grid_concavity = grid_concavity;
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

/// An organized cloud of one colour folded at x = 0 by a smooth fillet,
/// z = 1 -+ k * sqrt(x^2 + a^2) (metres): a valley (concave, seen from the
/// camera) or a ridge (convex). The normals turn ~7 degrees a grid step, under
/// the grid pass's 10, so only a concavity test can see the crease.
rgbd::FilteredCloud foldedSheet(bool concave) {
  const int w = 80, h = 40;
  const float step = 0.005f, k = 0.7f, a = 0.03f, sign = concave ? -1.0f : 1.0f;
  rgbd::FilteredCloud fc;
  fc.grid_step = 2;
  fc.frame_width = 2 * w;
  fc.frame_height = 2 * h;
  fc.camera.width = fc.frame_width;
  fc.camera.height = fc.frame_height;
  fc.camera.fx = fc.camera.fy = 525.0;
  fc.camera.cx = fc.frame_width / 2.0;
  fc.camera.cy = fc.frame_height / 2.0;
  fc.cloud->width = w;
  fc.cloud->height = h;
  fc.cloud->points.resize(w * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const float x = (c - w / 2 + 0.5f) * step, y = (r - h / 2) * step;
      const float root = std::sqrt(x * x + a * a), slope = sign * k * x / root;
      rgbd::CloudPoint& p = fc.cloud->points[r * w + c];
      p.x = x, p.y = y, p.z = 1.0f + sign * k * root;
      const Eigen::Vector3f n = Eigen::Vector3f(slope, 0, -1).normalized();  // toward the camera
      p.normal_x = n.x(), p.normal_y = n.y(), p.normal_z = n.z();
      p.r = p.g = p.b = 128;
    }
  return fc;
}

/// A flat sheet at z = 1 m printed in two colours (Lab distance ~80, so the
/// grid pass splits it) at x = 0, one grid column into a convex_patch tile, so
/// the tiling clips the left colour's last column into slices of 6 points.
/// Those points' normals lean 20 degrees toward the line, a shallow valley (as
/// a lid's edge disturbs the tangents of mOSD test55's flat box top): only the
/// slices see it; the patches of 36 points left of them do not.
rgbd::FilteredCloud twoColourSheet() {
  rgbd::FilteredCloud fc = foldedSheet(false);
  const int w = static_cast<int>(fc.cloud->width), h = static_cast<int>(fc.cloud->height);
  const int line = 6 * 6 + 1;  // first column of the right colour: the 7th tile's second column
  const Eigen::Vector3f leaning = Eigen::Vector3f(std::tan(20.0f * static_cast<float>(M_PI) / 180.0f), 0, -1).normalized();
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      rgbd::CloudPoint& p = fc.cloud->points[r * w + c];
      p.z = 1.0f;
      const Eigen::Vector3f n = c == line - 1 ? leaning : Eigen::Vector3f(0, 0, -1);
      p.normal_x = n.x(), p.normal_y = n.y(), p.normal_z = n.z();
      const bool left = c < line;
      p.r = left ? 200 : 40, p.g = 60, p.b = left ? 40 : 200;
    }
  return fc;
}

size_t convexSegmentsOfTwoColourSheet(int patch_support) {
  rgbd::SegmenterParams p;
  p.normal_dot_threshold = 0.9;  // 26 degrees: the grid pass keeps the leaning column with its colour
  p.remove_planes = false;
  p.convexity = true;
  p.grid_concavity = 0;
  p.min_points = 40;
  p.convex_patch = 6;
  p.convex_patch_support = patch_support;
  rgbd::Segmenter segmenter(p);
  return segmenter.compute(twoColourSheet()).segments.size();
}

TEST(Convexity, ClippedPatchesTakeTheirNeighboursNormals) {
  // The slices' connections across the line all look concave by 20 degrees, more
  // than convex_tolerance: cut. Widened by the patches beside them (7 > 6 points),
  // their normals lean ~7 degrees and the flat sheet is one segment.
  EXPECT_EQ(convexSegmentsOfTwoColourSheet(0), 2u);
  EXPECT_EQ(convexSegmentsOfTwoColourSheet(7), 1u);
}

/// Segments of the grid pass alone (no merging pass, no planes removed).
size_t gridSegmentsOfSheet(bool concave, double grid_concavity) {
  rgbd::SegmenterParams p;
  p.remove_planes = false;
  p.convexity = false;
  p.merge = false;
  p.grid_concavity = grid_concavity;
  rgbd::Segmenter segmenter(p);
  return segmenter.compute(foldedSheet(concave)).segments.size();
}

TEST(Convexity, GridConcavityCutsASmoothConcaveCrease) {
  // mOSD's stacked boxes of one print: the crease is blended over a few grid
  // points, so each edge bends little and only their concavity separates.
  EXPECT_EQ(gridSegmentsOfSheet(true, 0.0), 1u);
  EXPECT_EQ(gridSegmentsOfSheet(true, 0.04), 2u);
  // A ridge bends as much, the other way: one object.
  EXPECT_EQ(gridSegmentsOfSheet(false, 0.0), 1u);
  EXPECT_EQ(gridSegmentsOfSheet(false, 0.04), 1u);
  // Known limit, not asserted: the convexity pass may join the cut strips back
  // (their patch normals differ less than convex_tolerance), as it does here.
}

TEST(Convexity, RejectsBadPatchParameters) {
  rgbd::SegmenterParams p;
  p.convex_patch = 1;
  EXPECT_NE(p.problem().find("convex_patch"), std::string::npos);
  p = rgbd::SegmenterParams();
  p.convex_tolerance = -1;
  EXPECT_NE(p.problem().find("convex_tolerance"), std::string::npos);
  p = rgbd::SegmenterParams();
  p.grid_concavity = -0.1;
  EXPECT_NE(p.problem().find("grid_concavity"), std::string::npos);
  p = rgbd::SegmenterParams();
  p.convex_step = 0;
  EXPECT_NE(p.problem().find("convex_step"), std::string::npos);
  p.convex_step = p.distance_threshold * 2;  // wider than the grid's own neighbour distance
  EXPECT_NE(p.problem().find("convex_step"), std::string::npos);
  p.convex_step = 0.002;
  EXPECT_TRUE(p.problem().empty()) << p.problem();
  p.convex_patch_support = p.convex_patch * p.convex_patch + 1;  // more points than a patch has
  EXPECT_NE(p.problem().find("convex_patch_support"), std::string::npos);
  p.convex_patch_support = -1;
  EXPECT_NE(p.problem().find("convex_patch_support"), std::string::npos);
}

// Issue #16: where the bag leans on a desk, a chair or a wall, the fast pipeline (as configured)
// still gives it a segment of its own. The generated presets know each bag's pixels
// (SynthFrame::bag_ids), so "its own" is a pixel overlap, not a box. The bag against the wall
// (seg12-wall-slack) does not get one yet: its best segment overlaps it by less than 0.5 in 6 of 8
// frames (pixel IoU 0.36-0.70, median 0.47; it covers 0.48-0.73 of the bag, and 4-47% of it is not
// the bag), so it is not listed here (issue #16).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/segmenter/segmenter.hpp"
#include "rgbd/synth/generator.hpp"
#include "convexity_setup.hpp"
#include "test_support.hpp"

namespace {

// The best intersection over union of the bag's pixels with one segment's pixels.
double bestSegmentIou(const cv::Mat& labels, const cv::Mat& bag) {
  std::map<uint16_t, int> inside, total;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      const uint16_t l = labels.at<uint16_t>(y, x);
      if (l == 0) continue;
      ++total[l];
      if (bag.at<uint8_t>(y, x)) ++inside[l];
    }
  const int bag_pixels = cv::countNonZero(bag);
  double best = 0;
  for (const auto& [l, n] : inside) best = std::max(best, static_cast<double>(n) / (bag_pixels + total[l] - n));
  return best;
}

class LeaningBag : public ::testing::TestWithParam<std::string> {};

// Pixel IoU of each bag with its best segment over the preset's first 8 frames at seed 1, sorted.
std::vector<double> bagIous(const std::string& name, const rgbd::FrameSegmenterParams& params) {
  rgbd::synth::SequenceSpec spec = rgbd::synth::preset(name);
  spec.frames = 8;
  const rgbd::synth::SequenceGenerator gen(spec, 1);  // the evaluation suite's seed
  rgbd::FrameSegmenter segmenter(params);
  std::vector<double> ious;
  for (int i = 0; i < gen.size(); ++i) {
    const rgbd::synth::SynthFrame f = gen.render(i);
    const cv::Mat labels = rgbd::fullResolutionLabels(segmenter.compute(f.frame), f.frame.depth);
    for (size_t k = 0; k < f.labels.size(); ++k) {
      const cv::Mat bag = f.bag_ids == static_cast<int>(k + 1);
      ious.push_back(bestSegmentIou(labels, bag));
      EXPECT_GE(ious.back(), 0.5) << name << " frame " << i << " bag " << k + 1;
    }
  }
  EXPECT_GE(ious.size(), static_cast<size_t>(gen.size()));
  std::sort(ious.begin(), ious.end());
  if (!ious.empty())
    std::printf("%s: %zu bags, pixel IoU of the best segment: min %.2f, median %.2f\n", name.c_str(), ious.size(),
                ious.front(), ious[ious.size() / 2]);
  return ious;
}

TEST_P(LeaningBag, GetsASegmentOfItsOwn) { bagIous(GetParam(), rgbd::FrameSegmenterParams::fromConfig()); }

INSTANTIATE_TEST_SUITE_P(Presets, LeaningBag, ::testing::Values("seg10-desk", "seg11-chair"),
                         rgbd::test::DashlessName());

// The convexity set-up (modules/segmenter/README.md) on seg07's bag, which a step slack as wide as
// the grid's neighbour distance (convex_step 0.015) joined to the cabinet behind it (min IoU 0.39).
// seg11's bag on the chair: min 0.81. seg10's bag on the desk: min 0.70 (frame 6), which was 0.16
// while the plane search stopped at the chair back and left the desk top in (PlaneSearch below): a
// chain of one-point components along the bag's foot joined it to the desk. Not listed: seg12's bag
// against the wall, pixel IoU 0.45-0.68 (median 0.54; 0.32 before plane_foot_width bounded the foot
// pass, see PlaneFoot below).
class ConvexityBag : public ::testing::TestWithParam<std::string> {};

TEST_P(ConvexityBag, GetsASegmentOfItsOwn) { bagIous(GetParam(), rgbd::test::convexitySetUp()); }

INSTANTIATE_TEST_SUITE_P(Presets, ConvexityBag, ::testing::Values("seg07-drawers", "seg11-chair", "seg10-desk"),
                         rgbd::test::DashlessName());

// seg10's frame 6: the plane with the most sample inliers after the floor and two walls is the chair back
// in front (0.09 m^2, under plane_min_area), not the desk top behind it (0.75 m^2). With
// plane_face_skips 1 (the convexity set-up) the search looks past that face and removes the desk
// top, parallel to the floor 0.76 m above it; with 0 (the default) it stops at the face.
TEST(PlaneSearch, LooksPastTheChairBackToTheDeskTop) {
  rgbd::synth::SequenceSpec spec = rgbd::synth::preset("seg10-desk");
  spec.frames = 8;
  const rgbd::synth::SequenceGenerator gen(spec, 1);
  const rgbd::synth::SynthFrame f = gen.render(6);
  EXPECT_EQ(rgbd::FrameSegmenterParams::fromConfig().segmenter.plane_face_skips, 0) << "the default";
  auto deskTops = [&](int face_skips) {
    auto params = rgbd::FrameSegmenterParams::fromConfig();
    params.segmenter.plane_face_skips = face_skips;
    rgbd::FrameSegmenter segmenter(params);
    segmenter.compute(f.frame);
    const std::vector<rgbd::Plane>& planes = segmenter.segmenter().planes();
    if (planes.empty()) return -1;  // not even the floor
    int n = 0;  // planes parallel to the first (the floor) and over 0.5 m from it
    for (const rgbd::Plane& p : planes)
      n += p.normal.dot(planes.front().normal) > 0.99f && std::fabs(p.d - planes.front().d) > 0.5f;
    return n;
  };
  EXPECT_EQ(deskTops(1), 1);
  EXPECT_EQ(deskTops(0), 0) << "without the skip the search stops at the chair back";
}

// The foot pass (plane_foot_distance, used by the convexity set-up) takes a strip of grid points
// along a removed plane. seg12's bag leans on the wall at a shallow angle, so its back stays within
// the tolerance far from the wall's edge: before session 13 (tolerance x z^2 until session 12, no
// bound on the strip's width) the pass took most of the bag with the wall (pixel IoU of its best
// segment 0.16-0.70, median 0.32, against 0.43-0.72 without the pass). plane_foot_width bounds it.
TEST(PlaneFoot, TakesOnlyAStripOfTheBagLeaningOnTheWall) {
  rgbd::synth::SequenceSpec spec = rgbd::synth::preset("seg12-wall-slack");
  spec.frames = 8;
  const rgbd::synth::SequenceGenerator gen(spec, 1);
  const auto with = rgbd::test::convexitySetUp();
  auto without = with;
  without.segmenter.plane_foot_distance = 0;
  ASSERT_EQ(with.segmenter.plane_foot_width, 2) << "the default";
  rgbd::FrameSegmenter plain(without), footed(with);
  std::vector<double> ious;
  for (int i = 0; i < gen.size(); ++i) {
    const rgbd::synth::SynthFrame f = gen.render(i);
    const cv::Mat bag = f.bag_ids > 0;
    const double i0 = bestSegmentIou(rgbd::fullResolutionLabels(plain.compute(f.frame), f.frame.depth), bag);
    const double i1 = bestSegmentIou(rgbd::fullResolutionLabels(footed.compute(f.frame), f.frame.depth), bag);
    EXPECT_GE(i1, i0 - 0.1) << "frame " << i << ": the foot pass took the bag's body (pixel IoU " << i0 << " -> "
                             << i1 << ")";
    ious.push_back(i1);
  }
  std::sort(ious.begin(), ious.end());
  EXPECT_GE(ious[ious.size() / 2], 0.45);
  std::printf("seg12-wall-slack with the foot pass: pixel IoU min %.2f, median %.2f\n", ious.front(),
              ious[ious.size() / 2]);
}

}  // namespace

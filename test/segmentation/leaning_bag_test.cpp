// Issue #16: where the bag leans on a desk, a chair or a wall, the fast pipeline (as configured)
// still gives it a segment of its own. The generated presets know each bag's pixels
// (SynthFrame::bag_ids), so "its own" is a pixel overlap, not a box. The bag against the wall
// (seg12-wall-slack) does not get one yet: its best segment overlaps it by less than 0.5 in 6 of 8
// frames (pixel IoU 0.36-0.70, median 0.47; it covers 0.48-0.73 of the bag, and 4-47% of it is not
// the bag), so it is not listed here (issue #16).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/segmenter/segmenter.hpp"
#include "rgbd/synth/generator.hpp"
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

TEST_P(LeaningBag, GetsASegmentOfItsOwn) {
  rgbd::synth::SequenceSpec spec = rgbd::synth::preset(GetParam());
  spec.frames = 8;
  const rgbd::synth::SequenceGenerator gen(spec, 1);  // the evaluation suite's seed
  rgbd::FrameSegmenter segmenter(rgbd::FrameSegmenterParams::fromConfig());
  std::vector<double> ious;
  for (int i = 0; i < gen.size(); ++i) {
    const rgbd::synth::SynthFrame f = gen.render(i);
    const cv::Mat labels = rgbd::fullResolutionLabels(segmenter.compute(f.frame), f.frame.depth);
    for (size_t k = 0; k < f.labels.size(); ++k) {
      const cv::Mat bag = f.bag_ids == static_cast<int>(k + 1);
      ious.push_back(bestSegmentIou(labels, bag));
      EXPECT_GE(ious.back(), 0.5) << GetParam() << " frame " << i << " bag " << k + 1;
    }
  }
  ASSERT_GE(ious.size(), static_cast<size_t>(gen.size()));
  std::sort(ious.begin(), ious.end());
  std::printf("%s: %zu bags, pixel IoU of the best segment: min %.2f, median %.2f\n", GetParam().c_str(), ious.size(),
              ious.front(), ious[ious.size() / 2]);
}

INSTANTIATE_TEST_SUITE_P(Presets, LeaningBag, ::testing::Values("seg10-desk", "seg11-chair"),
                         rgbd::test::DashlessName());

}  // namespace

#include "rgbd/segmenter/segmentation_eval.hpp"

#include <map>
#include <stdexcept>
#include <unordered_map>

namespace rgbd {

SegmentationScore& SegmentationScore::operator+=(const SegmentationScore& o) {
  gt_segments += o.gt_segments;
  predicted_segments += o.predicted_segments;
  gt_pixels += o.gt_pixels;
  weighted_iou_sum += o.weighted_iou_sum;
  iou_sum += o.iou_sum;
  recalled += o.recalled;
  over_segmented += o.over_segmented;
  under_segmented += o.under_segmented;
  missed.insert(missed.end(), o.missed.begin(), o.missed.end());
  return *this;
}

SegmentationScore scoreSegmentation(const cv::Mat& predicted, const cv::Mat& gt, int min_gt_label) {
  if (predicted.size() != gt.size() || predicted.type() != CV_16UC1 || gt.type() != CV_16UC1)
    throw std::invalid_argument("predicted and ground-truth label images must both be CV_16UC1 of one size");
  std::map<int, double> gsize, psize;
  std::map<std::pair<int, int>, double> inter;
  for (int r = 0; r < gt.rows; ++r) {
    const uint16_t* g = gt.ptr<uint16_t>(r);
    const uint16_t* p = predicted.ptr<uint16_t>(r);
    for (int c = 0; c < gt.cols; ++c) {
      const bool is_gt = g[c] >= min_gt_label;
      if (is_gt) gsize[g[c]] += 1;
      if (p[c]) psize[p[c]] += 1;
      if (is_gt && p[c]) inter[{g[c], p[c]}] += 1;
    }
  }
  SegmentationScore s;
  s.gt_segments = static_cast<int>(gsize.size());
  s.predicted_segments = static_cast<int>(psize.size());
  std::map<int, double> best;
  std::map<int, int> pieces;          // GT -> predicted segments covering >= 20% of it
  std::map<int, int> covered_by;      // predicted -> GT segments it covers >= 50% of
  for (const auto& [key, n] : inter) {
    const auto [g, p] = key;
    const double iou = n / (gsize[g] + psize[p] - n);
    best[g] = std::max(best[g], iou);
    if (n >= 0.2 * gsize[g]) ++pieces[g];
    if (n >= 0.5 * gsize[g]) ++covered_by[p];
  }
  for (const auto& [g, size] : gsize) {
    const double b = best.count(g) ? best[g] : 0.0;
    s.gt_pixels += size;
    s.weighted_iou_sum += size * b;
    s.iou_sum += b;
    if (b >= 0.5)
      ++s.recalled;
    else
      s.missed.push_back(g);
    if (pieces[g] >= 2) ++s.over_segmented;
  }
  for (const auto& [p, k] : covered_by)
    if (k >= 2) ++s.under_segmented;
  return s;
}

}  // namespace rgbd

#pragma once
// Scoring a label image against ground-truth segments (mOSD: labels >= 20 are
// object parts; 0 invalid; 1-9 the table, which is not scored).
#include <opencv2/core.hpp>
#include <vector>

namespace rgbd {

struct SegmentationScore {
  int gt_segments = 0;            ///< ground-truth segments scored
  int predicted_segments = 0;     ///< distinct non-zero predicted labels
  double gt_pixels = 0;           ///< sum |G|
  double weighted_iou_sum = 0;    ///< sum |G| * bestIoU(G)
  double iou_sum = 0;             ///< sum bestIoU(G)
  int recalled = 0;               ///< GT segments with best IoU >= 0.5
  int over_segmented = 0;         ///< GT segments with >= 2 predicted segments each covering >= 20% of it
  int under_segmented = 0;        ///< predicted segments covering >= 50% of each of >= 2 GT segments
  std::vector<int> missed;         ///< labels of the GT segments with best IoU < 0.5 (one frame's; += appends)
  double weightedOverlap() const { return gt_pixels > 0 ? weighted_iou_sum / gt_pixels : 0; }
  double recall() const { return gt_segments ? double(recalled) / gt_segments : 0; }
  double meanIou() const { return gt_segments ? iou_sum / gt_segments : 0; }
  SegmentationScore& operator+=(const SegmentationScore& o);
};

/// Scores `predicted` (CV_16UC1, 0 = none) against `ground_truth` (CV_16UC1;
/// values >= min_gt_label are segments). Both images must have the same size.
SegmentationScore scoreSegmentation(const cv::Mat& predicted, const cv::Mat& ground_truth, int min_gt_label = 20);

}  // namespace rgbd

#pragma once
// Images of label maps, for the offline tools and tests (frames from PCD files: rgbd/pcd_frame.hpp).
#include <opencv2/core.hpp>

namespace rgbd {

/// A BGR image (for cv::imwrite) of `rgb` with every label in its own colour
/// blended over it and label borders drawn; `labels` CV_16UC1 of the same size.
cv::Mat overlayLabels(const cv::Mat& rgb, const cv::Mat& labels);

}  // namespace rgbd

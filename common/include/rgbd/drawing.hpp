#pragma once
// Drawing shared by every program that makes pictures (rgbd-viewer's panels, rgbd-eval's
// per-frame PNGs, rgbd-segment's overlays): one segment palette, one way to write text
// over a picture, one label overlay. Images are RGB unless a name says BGR.
#include <opencv2/core.hpp>
#include <string>

namespace rgbd {

/// A distinct colour (RGB) for segment `id` (> 0; 0 = black): golden-ratio hue steps, leaving
/// out the band within 25 degrees of red, which marks the best detection.
cv::Vec3b segmentColor(int id);

/// Text with a dark outline, legible over any picture (OpenCV's Hershey simplex font).
void outlinedText(cv::Mat& img, const std::string& text, cv::Point at, double scale,
                  const cv::Scalar& colour = cv::Scalar(230, 230, 230));

/// A label map (CV_16UC1, 0 = none) drawn over an RGB image: each label blended in its
/// segmentColor, its borders white. Returns BGR, for cv::imwrite. An empty image gives black.
cv::Mat overlayLabelsBgr(const cv::Mat& rgb, const cv::Mat& labels);

}  // namespace rgbd

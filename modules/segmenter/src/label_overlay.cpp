#include "rgbd/segmenter/label_overlay.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace rgbd {

cv::Mat overlayLabels(const cv::Mat& rgb, const cv::Mat& labels) {
  cv::Mat bgr;
  if (rgb.empty()) {
    bgr = cv::Mat(labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  } else {
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  }
  cv::Mat out = bgr.clone();
  std::unordered_map<uint16_t, cv::Vec3b> colours;
  auto colour = [&](uint16_t l) {
    auto it = colours.find(l);
    if (it != colours.end()) return it->second;
    // A well-spread colour per label (golden-ratio hue steps).
    const double hue = std::fmod(l * 0.618033988749895, 1.0);
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue * 180, 220, 255)), col;
    cv::cvtColor(hsv, col, cv::COLOR_HSV2BGR);
    return colours[l] = col.at<cv::Vec3b>(0, 0);
  };
  for (int r = 0; r < labels.rows && r < out.rows; ++r) {
    for (int c = 0; c < labels.cols && c < out.cols; ++c) {
      const uint16_t l = labels.at<uint16_t>(r, c);
      if (!l) continue;
      const cv::Vec3b k = colour(l);
      cv::Vec3b& px = out.at<cv::Vec3b>(r, c);
      const bool border = (c + 1 < labels.cols && labels.at<uint16_t>(r, c + 1) != l) ||
                          (r + 1 < labels.rows && labels.at<uint16_t>(r + 1, c) != l);
      for (int ch = 0; ch < 3; ++ch) px[ch] = border ? 255 : static_cast<uint8_t>((px[ch] + 2 * k[ch]) / 3);
    }
  }
  return out;
}

}  // namespace rgbd

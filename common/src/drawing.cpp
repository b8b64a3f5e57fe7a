#include "rgbd/drawing.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace rgbd {
namespace {

cv::Vec3b hsvToRgb(double hue_deg, double s, double v) {
  const double c = v * s;
  const double hp = std::fmod(hue_deg, 360.0) / 60.0;
  const double x = c * (1.0 - std::fabs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  if (hp < 1) { r = c; g = x; }
  else if (hp < 2) { r = x; g = c; }
  else if (hp < 3) { g = c; b = x; }
  else if (hp < 4) { g = x; b = c; }
  else if (hp < 5) { r = x; b = c; }
  else { r = c; b = x; }
  const double m = v - c;
  return {cv::saturate_cast<uchar>((r + m) * 255.0), cv::saturate_cast<uchar>((g + m) * 255.0),
          cv::saturate_cast<uchar>((b + m) * 255.0)};
}

}  // namespace

cv::Vec3b segmentColor(int id) {
  if (id <= 0) return {0, 0, 0};
  const double h = std::fmod(id * 0.618033988749895, 1.0);
  const double hue = 25.0 + h * 310.0;
  const double sat = 0.55 + 0.4 * ((id * 7) % 5) / 4.0;
  const double val = 0.95 - 0.2 * ((id * 3) % 3) / 2.0;
  return hsvToRgb(hue, sat, val);
}

void outlinedText(cv::Mat& img, const std::string& text, cv::Point at, double scale, const cv::Scalar& colour) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

cv::Mat overlayLabelsBgr(const cv::Mat& rgb, const cv::Mat& labels) {
  cv::Mat out;
  if (rgb.empty()) {
    out = cv::Mat(labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  } else {
    cv::cvtColor(rgb, out, cv::COLOR_RGB2BGR);
  }
  std::unordered_map<uint16_t, cv::Vec3b> colours;  // BGR, per label: looked up once
  auto colour = [&](uint16_t l) {
    auto it = colours.find(l);
    if (it != colours.end()) return it->second;
    const cv::Vec3b c = segmentColor(l);
    return colours[l] = cv::Vec3b(c[2], c[1], c[0]);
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

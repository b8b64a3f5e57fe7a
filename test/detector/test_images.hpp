#pragma once
// Images the detector tests construct (no data files): a textured prototype and
// scenes with that prototype pasted at known places.
#include <opencv2/imgproc.hpp>
#include <random>

namespace rgbd::detector_test {

/// A textured RGB image of rectangles, circles and lines, with mild noise; different seeds differ.
inline cv::Mat texturedImage(cv::Size size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> col(0, 255);
  cv::Mat img(size, CV_8UC3, cv::Scalar(col(rng), col(rng), col(rng)));
  std::uniform_int_distribution<int> px(0, size.width - 1), py(0, size.height - 1);
  const int area = size.area();
  const int shapes = std::max(8, area / 1500);
  for (int i = 0; i < shapes; ++i) {
    const cv::Scalar c(col(rng), col(rng), col(rng));
    const int kind = i % 3;
    const cv::Point p(px(rng), py(rng)), q(px(rng), py(rng));
    if (kind == 0)
      cv::rectangle(img, p, p + cv::Point((q.x - p.x) / 3, (q.y - p.y) / 3), c, cv::FILLED);
    else if (kind == 1)
      cv::circle(img, p, 3 + std::abs(q.x - p.x) / 8, c, cv::FILLED, cv::LINE_AA);
    else
      cv::line(img, p, q, c, 2, cv::LINE_AA);
  }
  cv::Mat noise(size, CV_8UC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(6));
  cv::add(img, noise, img);
  return img;
}

/// A smooth, nearly gradient-free background (a low ramp), so pasted objects stand out.
inline cv::Mat smoothBackground(cv::Size size) {
  cv::Mat img(size, CV_8UC3);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uint8_t>(90 + x / 16), static_cast<uint8_t>(100 + y / 16), 120);
  return img;
}

}  // namespace rgbd::detector_test

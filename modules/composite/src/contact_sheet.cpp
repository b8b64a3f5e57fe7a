#include "contact_sheet.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace rgbd::composite {

void ContactSheet::add(const RgbdFrame& frame, const cv::Rect& box, const std::string& caption) {
  const cv::Size half(frame.color.cols / 2, frame.color.rows / 2);
  cv::Mat bgr, color, depth8, depth;
  cv::cvtColor(frame.color, bgr, cv::COLOR_RGB2BGR);
  cv::resize(bgr, color, half, 0, 0, cv::INTER_AREA);
  // The frame's own depth range (2nd to 98th percentile), so that a table at ~1 m shows its shapes.
  std::vector<uint16_t> valid;
  for (int v = 0; v < frame.depth.rows; v += 2)
    for (int u = 0; u < frame.depth.cols; u += 2)
      if (const uint16_t mm = frame.depth.at<uint16_t>(v, u)) valid.push_back(mm);
  double lo = 500, hi = 5000;
  if (valid.size() > 10) {
    std::sort(valid.begin(), valid.end());
    lo = valid[valid.size() / 50];
    hi = std::max(lo + 100.0, static_cast<double>(valid[valid.size() * 49 / 50]));
  }
  frame.depth.convertTo(depth8, CV_8U, 255.0 / (hi - lo), -255.0 * lo / (hi - lo));
  cv::applyColorMap(depth8, depth, cv::COLORMAP_JET);
  depth.setTo(cv::Scalar(0, 0, 0), frame.depth == 0);
  cv::resize(depth, depth, half, 0, 0, cv::INTER_NEAREST);
  if (box.area() > 0) {
    const cv::Rect b(box.x / 2, box.y / 2, std::max(1, box.width / 2), std::max(1, box.height / 2));
    cv::rectangle(color, b, cv::Scalar(0, 255, 0), 1);
    cv::rectangle(depth, b, cv::Scalar(255, 255, 255), 1);
  }
  cv::Mat tile(half.height + 18, half.width * 2, CV_8UC3, cv::Scalar(30, 30, 30));
  color.copyTo(tile(cv::Rect(0, 18, half.width, half.height)));
  depth.copyTo(tile(cv::Rect(half.width, 18, half.width, half.height)));
  cv::putText(tile, caption, {4, 13}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  tiles_.push_back(tile);
}

void ContactSheet::write(const std::string& path) const {
  if (tiles_.empty()) throw std::runtime_error(path + ": no composite to show");
  const int tw = tiles_.front().cols, th = tiles_.front().rows;
  const int rows = (static_cast<int>(tiles_.size()) + columns_ - 1) / columns_;
  cv::Mat sheet(rows * (th + 4), columns_ * (tw + 4), CV_8UC3, cv::Scalar(0, 0, 0));
  for (size_t i = 0; i < tiles_.size(); ++i) {
    const int r = static_cast<int>(i) / columns_, c = static_cast<int>(i) % columns_;
    cv::Mat t;
    cv::resize(tiles_[i], t, {tw, th});  // backgrounds of another size
    t.copyTo(sheet(cv::Rect(c * (tw + 4), r * (th + 4), tw, th)));
  }
  if (!cv::imwrite(path, sheet)) throw std::runtime_error(path + ": cannot write the contact sheet");
}

}  // namespace rgbd::composite

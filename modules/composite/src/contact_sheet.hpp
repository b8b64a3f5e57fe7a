#pragma once
// A contact sheet of composites for looking at them: per tile the colour with the label box and
// the depth (colour-mapped over the frame's 2nd-98th percentile of depth, black = none) side by side, half size, with a caption.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/frame_codec.hpp"

namespace rgbd::composite {

class ContactSheet {
 public:
  explicit ContactSheet(int columns = 2) : columns_(columns) {}
  /// Adds a tile; box.area() == 0: no label drawn.
  void add(const RgbdFrame& frame, const cv::Rect& box, const std::string& caption);
  size_t size() const { return tiles_.size(); }
  /// Writes the PNG; throws std::runtime_error naming the file when it cannot.
  void write(const std::string& path) const;

 private:
  int columns_;
  std::vector<cv::Mat> tiles_;
};

}  // namespace rgbd::composite

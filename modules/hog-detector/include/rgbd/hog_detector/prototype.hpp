#pragma once
// Prototype images of the object to detect (the report uses one photo of a backpack).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rgbd {

struct Prototype {
  std::string name;  ///< file name or a label, for logs
  cv::Mat image;     ///< CV_8UC3, R,G,B order (like RgbdFrame::color)
  cv::Mat mask;      ///< optional CV_8UC1 of image's size; 0 = not the object (casts no HOG votes)
};

/// Loads a prototype photo; a PNG with an alpha channel uses alpha > 0 as its mask.
/// Throws std::runtime_error with a one-line reason when the file is missing,
/// unreadable, or smaller than one 16x16 HOG block.
Prototype loadPrototype(const std::string& path);

/// The reason a prototype cannot be used ("" when it can).
std::string prototypeProblem(const Prototype& prototype);

}  // namespace rgbd

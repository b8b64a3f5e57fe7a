#pragma once
// Frames from PCD files (organized Kinect clouds such as mOSD), and images of
// label maps, for the offline tools and tests.
#include <opencv2/core.hpp>
#include <string>

#include "rgbd/frame_codec.hpp"

namespace rgbd {

/// An organized PCD (x y z rgb/rgba [label]) as an RGB-D frame: depth = z in
/// mm, colour = rgb, camera fx = fy = 525 with the centre at the grid centre
/// (the Kinect's; the PCD holds no intrinsics). When `labels` is given and the
/// file has a `label` field it receives them (CV_16UC1), else it is left empty.
/// An unorganized cloud is put back on a 640x480 grid by projecting with the
/// Kinect intrinsics (fx = fy = 525, centre 319.5, 239.5).
/// Throws std::runtime_error naming the file when it cannot be read.
RgbdFrame loadPcdFrame(const std::string& path, cv::Mat* labels = nullptr);

/// A BGR image (for cv::imwrite) of `rgb` with every label in its own colour
/// blended over it and label borders drawn; `labels` CV_16UC1 of the same size.
cv::Mat overlayLabels(const cv::Mat& rgb, const cv::Mat& labels);

}  // namespace rgbd

#pragma once
// The support plane (table or floor) of a real RGB-D frame: RANSAC on the back-projected
// valid depth, keeping the plane with the most inliers among those whose normal is within
// max_tilt_deg of the camera's up (optical frame: y points down, so up is (0, -1, 0)).
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "rgbd/camera_model.hpp"

namespace rgbd::composite {

struct PlaneFitOptions {
  int step = 4;                   ///< use every step-th pixel in u and v (pixels)
  int iterations = 400;           ///< RANSAC hypotheses
  double inlier_base_m = 0.012;   ///< inlier distance at z: base + quad * z^2 (metres), as Kinect noise grows
  double inlier_quad = 0.004;     ///< ... (1/metre)
  double max_tilt_deg = 55.0;     ///< normal within this angle of the camera's up (degrees)
  double min_depth_m = 0.4;       ///< depth used for the fit (metres)
  double max_depth_m = 6.0;
  int min_inliers = 300;          ///< subsampled inliers a plane needs (~1/16 of its pixels at step 4)
  int erode_px = 3;               ///< the full-grid inlier mask is eroded by this (pixels), off edges
  uint64_t seed = 1;              ///< RANSAC's random stream
};

struct SupportPlane {
  Eigen::Vector3f normal{0, -1, 0};  ///< unit, pointing to the camera's side (up)
  float offset = 0;                  ///< normal . p + offset = 0 on the plane (metres); > 0: camera above
  double tilt_deg = 0;               ///< angle between normal and the camera's up (degrees)
  cv::Mat inliers;                   ///< CV_8UC1 on the frame's grid, 255 = pixel on the plane
  int inlier_pixels = 0;             ///< non-zero pixels of `inliers`
  /// Signed height of p above the plane (metres).
  float height(const Eigen::Vector3f& p) const { return normal.dot(p) + offset; }
};

/// Fits the support plane of depth (CV_16UC1 millimetres, 0 = none) seen by camera.
/// Returns nothing, with a one-line *reason, when no plane within max_tilt_deg has
/// min_inliers (or the depth is not CV_16UC1 of the camera's size).
std::optional<SupportPlane> fitSupportPlane(const cv::Mat& depth_mm, const CameraModel& camera,
                                            const PlaneFitOptions& options, std::string* reason);

}  // namespace rgbd::composite

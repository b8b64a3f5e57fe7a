#pragma once
// Pinhole camera model of the colour camera (depth registered to colour).
#include <Eigen/Core>
#include <cmath>
#include <string>

namespace rgbd {

class camera_intrinsics_t;

/// Intrinsics on a pixel grid of width x height. Optical frame: x right, y down, z forward.
struct CameraModel {
  double fx = 525.0;  ///< focal length along u, pixels
  double fy = 525.0;  ///< focal length along v, pixels
  double cx = 319.5;  ///< principal point u, pixels
  double cy = 239.5;  ///< principal point v, pixels
  int width = 640;    ///< pixels
  int height = 480;   ///< pixels

  /// The point at pixel (u, v) with depth z (metres) along the optical axis.
  Eigen::Vector3f backProject(double u, double v, double z) const {
    return {static_cast<float>((u - cx) * z / fx), static_cast<float>((v - cy) * z / fy),
            static_cast<float>(z)};
  }

  /// Pixel of a point; false when the point is behind the camera or not finite.
  bool project(const Eigen::Vector3f& p, double& u, double& v) const {
    if (!(p.z() > 0.0f) || !std::isfinite(p.x()) || !std::isfinite(p.y())) return false;
    u = fx * p.x() / p.z() + cx;
    v = fy * p.y() / p.z() + cy;
    return true;
  }

  bool contains(double u, double v) const {
    return u >= 0.0 && v >= 0.0 && u < width && v < height;
  }

  /// The same camera on a grid subsampled by `step` (pixel (c, r) = full-grid pixel (c*step, r*step)).
  CameraModel subsampled(int step) const;

  /// A reason when the model cannot be used (non-positive focal length, empty grid), else "".
  std::string problem() const;

  camera_intrinsics_t toMessage() const;
  static CameraModel fromMessage(const camera_intrinsics_t& msg, int width, int height);
};

}  // namespace rgbd

#pragma once
// Small synthetic RGB-D inputs for the composite tests: a camera at a known height looking
// down at a floor (and optionally a wall), and a flat-coloured cut-out.
#include <Eigen/Core>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "rgbd/composite/cutout.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd::composite::test {

/// The floor's up in the camera frame for a camera pitched down by pitch_deg.
inline Eigen::Vector3f floorUp(double pitch_deg) {
  const double a = pitch_deg * M_PI / 180.0;
  return {0.0f, static_cast<float>(-std::cos(a)), static_cast<float>(-std::sin(a))};
}

/// A camera height_m above a grey floor, pitched down; rows above wall_rows show a wall at
/// wall_m (depth along the optical axis) when wall_rows > 0.
inline RgbdFrame floorScene(double height_m = 1.2, double pitch_deg = 45, int wall_rows = 0, double wall_m = 3.0) {
  RgbdFrame f;
  f.camera = CameraModel{};
  f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 110, 100));
  f.depth = cv::Mat(480, 640, CV_16UC1, cv::Scalar(0));
  const Eigen::Vector3f n = floorUp(pitch_deg);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3f r((u - f.camera.cx) / f.camera.fx, (v - f.camera.cy) / f.camera.fy, 1.0f);
      double z = 0;
      if (v < wall_rows) {
        z = wall_m;
      } else if (n.dot(r) < 0) {
        z = -height_m / n.dot(r);
      }
      if (z > 0 && z < 8) f.depth.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(z * 1000));
    }
  return f;
}

/// A red rounded "backpack" 60 x 80 px (an ellipse mask).
inline BackpackCutout redCutout() {
  BackpackCutout c;
  c.name = "red_ellipse";
  c.photo = "red";
  c.rgb = cv::Mat(80, 60, CV_8UC3, cv::Scalar(200, 30, 30));
  c.mask = cv::Mat::zeros(80, 60, CV_8UC1);
  cv::ellipse(c.mask, {30, 40}, {29, 39}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  return c;
}

}  // namespace rgbd::composite::test

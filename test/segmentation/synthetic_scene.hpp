#pragma once
// A ray-cast RGB-D frame with a known answer: a table plane 0.4 m below the
// camera and two boxes standing on it. Every pixel knows which object it saw.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>
#include <opencv2/core.hpp>

#include "rgbd/frame_codec.hpp"

namespace rgbd::synthetic {

struct Box {
  Eigen::Vector3f lo, hi;
  cv::Vec3b rgb;
};

struct SyntheticScene {
  RgbdFrame frame;
  cv::Mat truth;  ///< CV_16UC1: 0 none, 1 plane, 2 + k box k
  std::vector<Box> boxes;
};

/// The table and `boxes` (axis-aligned, metres, optical frame: y down).
inline SyntheticScene makeBoxScene(const std::vector<Box>& boxes, int width = 640, int height = 480) {
  SyntheticScene s;
  s.boxes = boxes;
  const float plane_y = 0.40f;  // table: y = 0.4 m (optical frame, y down)
  RgbdFrame& f = s.frame;
  f.camera.width = width;
  f.camera.height = height;
  f.camera.fx = f.camera.fy = 525.0 * width / 640.0;
  f.camera.cx = (width - 1) / 2.0;
  f.camera.cy = (height - 1) / 2.0;
  f.color = cv::Mat(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  f.depth = cv::Mat::zeros(height, width, CV_16UC1);
  s.truth = cv::Mat::zeros(height, width, CV_16UC1);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Eigen::Vector3f d((u - f.camera.cx) / f.camera.fx, (v - f.camera.cy) / f.camera.fy, 1.0f);
      float best = std::numeric_limits<float>::infinity();
      int what = 0;
      cv::Vec3b colour;
      if (d.y() > 1e-6f) {
        const float t = plane_y / d.y();
        const Eigen::Vector3f p = t * d;
        if (t < 3.0f && std::fabs(p.x()) < 1.0f) {
          best = t;
          what = 1;
          // A slightly textured wooden table.
          colour = cv::Vec3b(190 + ((u / 16 + v / 16) % 2) * 6, 160, 120);
        }
      }
      for (size_t k = 0; k < s.boxes.size(); ++k) {
        const Box& b = s.boxes[k];
        float t0 = 0, t1 = std::numeric_limits<float>::infinity();
        bool hit = true;
        for (int a = 0; a < 3 && hit; ++a) {
          if (std::fabs(d[a]) < 1e-9f) {
            hit = b.lo[a] <= 0 && 0 <= b.hi[a];  // the ray starts at the origin
            continue;
          }
          float ta = b.lo[a] / d[a], tb = b.hi[a] / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
          hit = t0 <= t1;
        }
        if (hit && t0 > 0 && t0 < best) {
          best = t0;
          what = 2 + static_cast<int>(k);
          colour = b.rgb;
        }
      }
      if (!what) continue;
      f.depth.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround(best * 1000.0f));  // z = t since d.z = 1
      f.color.at<cv::Vec3b>(v, u) = colour;
      s.truth.at<uint16_t>(v, u) = static_cast<uint16_t>(what);
    }
  }
  return s;
}

inline SyntheticScene makeTwoBoxScene(int width = 640, int height = 480) {
  return makeBoxScene({{{-0.30f, 0.20f, 1.00f}, {-0.08f, 0.40f, 1.20f}, {200, 30, 30}},
                       {{0.08f, 0.25f, 1.10f}, {0.30f, 0.40f, 1.35f}, {30, 60, 200}}},
                      width, height);
}

}  // namespace rgbd::synthetic

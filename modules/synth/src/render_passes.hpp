#pragma once
// The renderer's passes over one frame (generator.cpp runs them in order): the room and the
// meshes fill a G-buffer, the shading pass turns it into colour, ideal depth and bag ids.
#include <opencv2/core.hpp>
#include <cstdint>
#include <vector>

#include "scene.hpp"

namespace rgbd::synth::render {

/// The visible surface of every pixel, as separate arrays so the room pass vectorises.
struct GBuffer {
  std::vector<float> z;         ///< depth along the optical axis, metres
  std::vector<float> b1, b2;    ///< barycentrics of vertices 1 and 2 (meshes only)
  std::vector<int32_t> tri;     ///< triangle index, or the room face 0..5
  std::vector<int32_t> mesh;    ///< -1 = room
  void resize(size_t n) {
    z.resize(n);
    b1.resize(n);
    b2.resize(n);
    tri.resize(n);
    mesh.resize(n);
  }
};

/// The camera of one frame.
struct View {
  Mat3 r_wc;  ///< world from camera (may be a reflection: the world is x right, y up, z forward)
  Vec3 eye;
  float fx, fy, cx, cy;
  int w, h;
  /// The camera ray of pixel (0, y); pixel (x, y)'s is rowRay(y) + x * rayDx(), with unit camera z,
  /// so a distance along it is the depth.
  Vec3 rowRay(int y) const { return r_wc * Vec3((0 - cx) / fx, (y - cy) / fy, 1.0f); }
  Vec3 rayDx() const { return r_wc.col(0) / fx; }
};

/// Pass 3: per pixel of the G-buffer, the surface's normal, albedo and light (ambient, the
/// shadowed sun, the lamp), the tone curve; `depth` (CV_32FC1, metres, 0 = none), `color`
/// (CV_8UC3) and `bag_ids` (CV_8UC1, 0 = no bag) are allocated here.
void shade(const Scene& sc, const Lighting& lighting, const View& view, const GBuffer& gb, cv::Mat& color,
           cv::Mat& depth, cv::Mat& bag_ids);

}  // namespace rgbd::synth::render

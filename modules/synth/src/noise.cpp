
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "random.hpp"
#include "rgbd/synth/kinect_noise.hpp"

namespace rgbd::synth {
namespace {

/// In-place 3x3 binomial blur ([1 2 1] x [1 2 1] / 16, borders replicated) of a CV_8UC3 image.
/// Hand-written because cv::GaussianBlur measured ~10 ms here on a frame fresh from the renderer.
void blur121(cv::Mat& img) {
  const int w = img.cols, h = img.rows, n = w * 3;
  std::vector<uint16_t> horiz(static_cast<size_t>(n) * h);
  for (int y = 0; y < h; ++y) {
    const uint8_t* p = img.ptr<uint8_t>(y);
    uint16_t* o = horiz.data() + static_cast<size_t>(y) * n;
    for (int i = 0; i < n; ++i) {
      const int l = i >= 3 ? i - 3 : i, r = i + 3 < n ? i + 3 : i;
      o[i] = static_cast<uint16_t>(p[l] + 2 * p[i] + p[r]);
    }
  }
  for (int y = 0; y < h; ++y) {
    const uint16_t* a = horiz.data() + static_cast<size_t>(y > 0 ? y - 1 : y) * n;
    const uint16_t* b = horiz.data() + static_cast<size_t>(y) * n;
    const uint16_t* c = horiz.data() + static_cast<size_t>(y + 1 < h ? y + 1 : y) * n;
    uint8_t* o = img.ptr<uint8_t>(y);
    for (int i = 0; i < n; ++i) o[i] = static_cast<uint8_t>((a[i] + 2 * b[i] + c[i] + 8) >> 4);
  }
}

}  // namespace

double KinectNoiseSpec::sigmaAt(double z) const {
  const double fb = baseline_m * ir_focal_px;
  const double sd = std::sqrt(sigma_disparity_px * sigma_disparity_px +
                              disparity_step_px * disparity_step_px / 12.0);
  return z * z / fb * sd;
}

cv::Mat KinectNoiseModel::applyDepth(const cv::Mat& depth_m, uint64_t seed) const {
  if (depth_m.type() != CV_32FC1) throw std::invalid_argument("applyDepth: depth must be CV_32FC1 metres");
  const int w = depth_m.cols, h = depth_m.rows;
  cv::Mat out(h, w, CV_16UC1, cv::Scalar(0));
  if (!spec_.enabled) {
    for (int v = 0; v < h; ++v) {
      const float* z = depth_m.ptr<float>(v);
      uint16_t* o = out.ptr<uint16_t>(v);
      for (int u = 0; u < w; ++u)
        if (z[u] > 0 && std::isfinite(z[u]) && z[u] < 65.0f) o[u] = static_cast<uint16_t>(std::lround(z[u] * 1000.0f));
    }
    return out;
  }
  const float fb = static_cast<float>(spec_.baseline_m * spec_.ir_focal_px);
  const int dx = spec_.misregistration_dx, dy = spec_.misregistration_dy;
  Rng rng(seed);
  const float* gauss = gaussianTableData();
  // The ideal depth as the depth camera sees it (shifted: misregistration), padded by one
  // pixel of "no depth" so the neighbour tests need no bounds checks.
  const int pw = w + 2;
  std::vector<float> zi(static_cast<size_t>(pw) * (h + 2), 0.0f);
  for (int v = 0; v < h; ++v) {
    const int sv = v - dy;
    if (sv < 0 || sv >= h) continue;
    const float* src = depth_m.ptr<float>(sv);
    float* dst = zi.data() + static_cast<size_t>(v + 1) * pw + 1;
    for (int u = std::max(0, dx); u < std::min(w, w + dx); ++u) {
      const float z = src[u - dx];
      dst[u] = (z > 0 && std::isfinite(z)) ? z : 0.0f;
    }
  }
  std::vector<float> disp(static_cast<size_t>(w));
  std::vector<uint8_t> shadow(static_cast<size_t>(w));
  const float inv_step = static_cast<float>(1.0 / spec_.disparity_step_px);
  const float step = static_cast<float>(spec_.disparity_step_px);
  const float sd = static_cast<float>(spec_.sigma_disparity_px);
  const float jump = static_cast<float>(spec_.edge_jump_m);
  const float zmin = static_cast<float>(spec_.min_range_m), zmax = static_cast<float>(spec_.max_range_m);
  const uint32_t drop_threshold = static_cast<uint32_t>(std::clamp(spec_.edge_dropout, 0.0, 1.0) * 65535.0);
  for (int v = 0; v < h; ++v) {
    const float* z = zi.data() + static_cast<size_t>(v + 1) * pw + 1;
    for (int u = 0; u < w; ++u) disp[u] = z[u] > 0 ? fb / z[u] : 0.0f;
    // Projector shadow: the pixel is hidden from the projector when a nearer pixel k to its
    // right has a disparity larger by at least k (the projector sits to the camera's side).
    std::fill(shadow.begin(), shadow.end(), 0);
    if (spec_.projector_shadow) {
      float m = -1e9f;
      for (int u = w - 2; u >= 0; --u) {
        m = std::max(m, disp[u + 1]) - 1.0f;
        if (disp[u] > 0 && m > disp[u] + 0.5f) shadow[u] = 1;
      }
    }
    uint16_t* o = out.ptr<uint16_t>(v);
    for (int u = 0; u < w; ++u) {
      if (disp[u] <= 0 || shadow[u]) continue;
      const float zc = z[u];
      // Depth discontinuity: Kinect's block matching fails there about half the time.
      const float tol = jump * zc;
      auto jumps = [&](float n) { return n > 0 && std::fabs(n - zc) > tol; };
      const bool edge = jumps(z[u - 1]) || jumps(z[u + 1]) || jumps(z[u - pw]) || jumps(z[u + pw]);
      const uint64_t bits = rng.next();
      if (edge && static_cast<uint32_t>(bits & 0xffff) < drop_threshold) continue;
      const float d = disp[u] + sd * gauss[(bits >> 16) & 0xffff];
      const float q = static_cast<float>(static_cast<int>(d * inv_step + 0.5f)) * step;
      if (q <= 0) continue;
      const float zn = fb / q;
      if (zn < zmin || zn > zmax) continue;
      o[u] = static_cast<uint16_t>(zn * 1000.0f + 0.5f);
    }
  }
  return out;
}

void KinectNoiseModel::applyColor(cv::Mat& color, uint64_t seed) const {
  if (color.type() != CV_8UC3) throw std::invalid_argument("applyColor: colour must be CV_8UC3");
  if (!spec_.enabled) return;
  if (spec_.color_blur) blur121(color);
  if (spec_.color_sigma <= 0) return;
  Rng rng(seed ^ 0x9e3779b97f4a7c15ULL);
  const float s = static_cast<float>(spec_.color_sigma);
  const float* gauss = gaussianTableData();
  for (int v = 0; v < color.rows; ++v) {
    uint8_t* p = color.ptr<uint8_t>(v);
    const int n = color.cols * 3;
    for (int i = 0; i < n; i += 3) {
      const uint64_t bits = rng.next();
      for (int c = 0; c < 3; ++c) {
        const float x = p[i + c] + s * gauss[(bits >> (c * 16)) & 0xffff];
        p[i + c] = static_cast<uint8_t>(std::clamp(x + 0.5f, 0.0f, 255.0f));
      }
    }
  }
}

}  // namespace rgbd::synth

// The fast filter's depth-adaptive windows (depth_adaptive, reference_depth_m):
// a far, noisy plane gets steadier normals; near frames are unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "rgbd/cloud_filter/cloud_filter.hpp"

namespace {

// A wall facing the camera at `z` metres with Kinect-like depth noise
// (sigma = 1.2 mm + 1.9 mm * (z - 0.4)^2, Nguyen et al. 2012), fixed seed.
rgbd::RgbdFrame noisyWall(float z) {
  rgbd::RgbdFrame f;
  f.camera.width = 640;
  f.camera.height = 480;
  f.camera.cx = 319.5;
  f.camera.cy = 239.5;
  f.color = cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  f.depth = cv::Mat(480, 640, CV_16UC1);
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(0.f, 0.0012f + 0.0019f * (z - 0.4f) * (z - 0.4f));
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) f.depth.at<uint16_t>(v, u) = static_cast<uint16_t>(std::lround((z + noise(rng)) * 1000));
  return f;
}

// Mean angle, degrees, between the cloud's normals and the wall's (0, 0, -1).
double meanNormalError(const rgbd::FilteredCloud& c, int* valid) {
  double sum = 0;
  *valid = 0;
  for (const auto& p : c.cloud->points) {
    if (!std::isfinite(p.normal_z)) continue;
    sum += std::acos(std::min(1.0, std::max(-1.0, -static_cast<double>(p.normal_z)))) * 180 / M_PI;
    ++*valid;
  }
  return *valid ? sum / *valid : 180;
}

rgbd::CloudFilterParams params(bool adaptive) {
  rgbd::CloudFilterParams p;  // the code defaults: smooth 1, normals 2 grid pixels
  p.max_depth = 8.0;
  p.depth_adaptive = adaptive;
  p.reference_depth_m = 1.5;
  return p;
}

TEST(DepthAdaptiveFilter, FarNoisyWallGetsSteadierNormals) {
  const rgbd::RgbdFrame wall = noisyWall(6.0f);
  int n_fixed = 0, n_adaptive = 0;
  const double fixed = meanNormalError(rgbd::CloudFilter(params(false)).compute(wall), &n_fixed);
  const double adaptive = meanNormalError(rgbd::CloudFilter(params(true)).compute(wall), &n_adaptive);
  std::cout << "wall at 6 m: mean normal error " << fixed << " deg fixed (" << n_fixed << " normals), " << adaptive
            << " deg depth-adaptive (" << n_adaptive << ")\n";
  EXPECT_GT(n_adaptive, 0.9 * 320 * 240);
  EXPECT_LT(adaptive, 0.5 * fixed);  // windows 4x wider at 6 m
}

TEST(DepthAdaptiveFilter, NearFramesAreUnchanged) {
  const rgbd::RgbdFrame wall = noisyWall(1.2f);  // nearer than reference_depth_m: same windows
  const rgbd::FilteredCloud a = rgbd::CloudFilter(params(false)).compute(wall);
  const rgbd::FilteredCloud b = rgbd::CloudFilter(params(true)).compute(wall);
  ASSERT_EQ(a.cloud->size(), b.cloud->size());
  for (size_t i = 0; i < a.cloud->size(); ++i) {
    const auto &p = a.cloud->points[i], &q = b.cloud->points[i];
    ASSERT_FLOAT_EQ(p.z, q.z);
    if (std::isfinite(p.normal_z)) {
      ASSERT_FLOAT_EQ(p.normal_z, q.normal_z);
    }
  }
}

TEST(DepthAdaptiveFilter, RejectsUnusableReferenceDepth) {
  rgbd::CloudFilterParams p = params(true);
  p.reference_depth_m = 0;
  EXPECT_NE(p.problem().find("reference_depth_m"), std::string::npos);
  p.reference_depth_m = 1.5;
  EXPECT_EQ(p.problem(), "");
}

}  // namespace

#pragma once
// A Kinect v1 depth/colour noise model applied to ideal rendered images.
//
// Depth: the Kinect measures disparity between its IR projector and camera
// (baseline b = 7.5 cm, IR focal length f = 580 px). Gaussian noise of constant
// standard deviation in disparity, then quantisation to 1/8 pixel, gives a depth
// error growing with z^2 (sigma_z ~= z^2 * sigma_d / (f b); Khoshelham & Elberink
// 2012). Depth is missing outside [min_range, max_range], in the projector's
// shadow left of foreground edges, and at random at depth discontinuities.
#include <cstdint>
#include <opencv2/core.hpp>

namespace rgbd::synth {

struct KinectNoiseSpec {
  bool enabled = true;
  double baseline_m = 0.075;          ///< IR projector to IR camera, metres
  double ir_focal_px = 580.0;         ///< IR camera focal length, pixels
  double sigma_disparity_px = 0.07;   ///< disparity noise std, pixels
  double disparity_step_px = 0.125;   ///< disparity quantisation (1/8 px)
  double min_range_m = 0.5;           ///< closer than this: no depth
  double max_range_m = 8.0;           ///< farther than this: no depth
  bool projector_shadow = true;       ///< no depth left of foreground edges
  double edge_jump_m = 0.04;          ///< a neighbour this much (x z) nearer/farther is an edge
  double edge_dropout = 0.5;          ///< probability an edge pixel has no depth
  int misregistration_dx = 2;         ///< depth image shifted right by this many pixels vs colour
  int misregistration_dy = 1;         ///< ... and down
  double color_sigma = 2.5;           ///< colour noise std, 8-bit levels
  bool color_blur = true;             ///< the Kinect RGB camera is soft: 3x3 binomial blur

  /// Depth std (metres) predicted at depth z (noise + quantisation, first order).
  double sigmaAt(double z_m) const;
};

/// Applies KinectNoiseSpec. Deterministic: the same seed gives the same output.
class KinectNoiseModel {
 public:
  explicit KinectNoiseModel(const KinectNoiseSpec& spec = {}) : spec_(spec) {}
  const KinectNoiseSpec& spec() const { return spec_; }

  /// Ideal depth (CV_32FC1 metres along the optical axis, 0 or inf = none) to a Kinect
  /// depth image (CV_16UC1 millimetres, 0 = none), same size.
  cv::Mat applyDepth(const cv::Mat& depth_m, uint64_t seed) const;
  /// Adds colour noise (and blur) in place to a CV_8UC3 image.
  void applyColor(cv::Mat& color, uint64_t seed) const;

 private:
  KinectNoiseSpec spec_;
};

}  // namespace rgbd::synth

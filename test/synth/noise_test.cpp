// The Kinect noise model: statistics on flat synthetic depth where the truth is known.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "rgbd/synth/kinect_noise.hpp"

using namespace rgbd::synth;

namespace {

struct Stats {
  double mean = 0, std = 0, valid_fraction = 0;
};

Stats flatWall(const KinectNoiseModel& model, float z, uint64_t seed) {
  const cv::Mat ideal(240, 320, CV_32FC1, cv::Scalar(z));
  const cv::Mat d = model.applyDepth(ideal, seed);
  // Inner region: away from the padded borders (which count as missing neighbours).
  const cv::Mat inner = d(cv::Rect(10, 10, 300, 220));
  cv::Mat metres;
  inner.convertTo(metres, CV_64F, 1e-3);
  const cv::Mat valid = inner > 0;
  cv::Scalar m, s;
  cv::meanStdDev(metres, m, s, valid);
  return {m[0], s[0], cv::countNonZero(valid) / static_cast<double>(inner.total())};
}

}  // namespace

TEST(KinectNoise, StdGrowsWithDepthSquared) {
  const KinectNoiseModel model;
  double ratio_min = 1e9, ratio_max = 0;
  // Depths chosen off the disparity grid's special points; five distances 1-5 m.
  for (const float z : {1.03f, 2.07f, 3.11f, 4.13f, 5.17f}) {
    const Stats st = flatWall(model, z, 42);
    EXPECT_GT(st.valid_fraction, 0.99) << z;
    const double expected = model.spec().sigmaAt(z);
    EXPECT_NEAR(st.std, expected, 0.3 * expected) << "z = " << z;
    EXPECT_NEAR(st.mean, z, 0.5 * expected + 0.001) << "unbiased at z = " << z;
    const double ratio = st.std / (z * z);
    ratio_min = std::min(ratio_min, ratio);
    ratio_max = std::max(ratio_max, ratio);
  }
  EXPECT_LT(ratio_max / ratio_min, 1.5) << "std / z^2 should be about constant";
  // Roughly the published Kinect figure: ~1.5 mm at 1 m, ~4 cm at 5 m.
  EXPECT_NEAR(model.spec().sigmaAt(1.0), 0.0018, 0.0008);
}

TEST(KinectNoise, NoDepthOutsideTheRange) {
  const KinectNoiseModel model;
  EXPECT_EQ(flatWall(model, 9.0f, 1).valid_fraction, 0.0);
  EXPECT_EQ(flatWall(model, 0.4f, 1).valid_fraction, 0.0);
  EXPECT_GT(flatWall(model, 7.0f, 1).valid_fraction, 0.9);
  EXPECT_GT(flatWall(model, 0.6f, 1).valid_fraction, 0.99);
}

TEST(KinectNoise, ProjectorShadowLeftOfAForegroundObject) {
  KinectNoiseSpec spec;
  spec.misregistration_dx = spec.misregistration_dy = 0;
  spec.edge_dropout = 0;
  const KinectNoiseModel model(spec);
  cv::Mat ideal(100, 300, CV_32FC1, cv::Scalar(3.0f));
  ideal(cv::Rect(150, 20, 60, 60)).setTo(1.0f);  // a box 1 m away in front of a wall at 3 m
  const cv::Mat d = model.applyDepth(ideal, 5);
  // Shadow width = f b (1/1 - 1/3) = 580 * 0.075 * 2/3 = 29 px, left of the box only.
  const int row = 50;
  int zeros_left = 0;
  for (int x = 149; x >= 0 && d.at<uint16_t>(row, x) == 0; --x) ++zeros_left;
  EXPECT_NEAR(zeros_left, 29, 2);
  EXPECT_GT(d.at<uint16_t>(row, 212), 0);
  EXPECT_GT(d.at<uint16_t>(row, 180), 0);
  EXPECT_GT(d.at<uint16_t>(10, 140), 0);  // above the box: no shadow
}

TEST(KinectNoise, MisregistrationShiftsDepthAgainstColour) {
  KinectNoiseSpec spec;
  spec.enabled = true;
  spec.sigma_disparity_px = 0;
  spec.projector_shadow = false;
  spec.edge_dropout = 0;
  spec.misregistration_dx = 3;
  spec.misregistration_dy = 2;
  cv::Mat ideal(50, 50, CV_32FC1, cv::Scalar(2.0f));
  ideal(cv::Rect(10, 10, 10, 10)).setTo(1.0f);
  const cv::Mat d = KinectNoiseModel(spec).applyDepth(ideal, 1);
  EXPECT_LT(d.at<uint16_t>(12, 13), 1100);  // ideal (10,10) lands at (13,12)
  EXPECT_GT(d.at<uint16_t>(11, 12), 1500);
}

TEST(KinectNoise, DeterministicAndDisabled) {
  const KinectNoiseModel model;
  const cv::Mat ideal(60, 80, CV_32FC1, cv::Scalar(2.5f));
  EXPECT_EQ(cv::norm(model.applyDepth(ideal, 3), model.applyDepth(ideal, 3), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(model.applyDepth(ideal, 3), model.applyDepth(ideal, 4), cv::NORM_INF), 0);
  KinectNoiseSpec off;
  off.enabled = false;
  const cv::Mat exact = KinectNoiseModel(off).applyDepth(ideal, 3);
  EXPECT_EQ(cv::countNonZero(exact != 2500), 0);
  cv::Mat colour(10, 10, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::Mat copy = colour.clone();
  model.applyColor(colour, 1);
  EXPECT_GT(cv::norm(colour, copy, cv::NORM_INF), 0);
  EXPECT_THROW(model.applyDepth(cv::Mat(4, 4, CV_16UC1), 1), std::invalid_argument);
}

TEST(KinectNoise, ColourNoiseStatisticsOnFlatGrey) {
  const KinectNoiseModel model;
  cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  model.applyColor(grey, 11);  // the blur leaves a flat image flat
  cv::Scalar m, s;
  cv::meanStdDev(grey.reshape(1), m, s);
  EXPECT_NEAR(m[0], 128.0, 0.02);
  EXPECT_NEAR(s[0], model.spec().color_sigma, 0.05);  // rounding adds 1/12 to the variance
}

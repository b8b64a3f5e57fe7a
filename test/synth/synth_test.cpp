// The generator: determinism, and labels and depth that agree with the
// geometry that was placed (the answer is known).
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/synth/generator.hpp"

using namespace rgbd::synth;

namespace {

bool sameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

/// An empty room, one full bag standing on the floor 2.5 m ahead of a level camera at its
/// mid height: optical-axis depth equals world z.
SequenceSpec oneBag(bool noise) {
  SequenceSpec s;
  s.name = "test-one-bag";
  s.frames = 1;
  s.clutter = 0;
  s.posters = 0;
  BagSpec b;
  b.offset = Eigen::Vector2f(0, 2.5f);
  s.bags.push_back(b);
  s.camera.rig = CameraRig::kRobot;
  s.camera.start = s.camera.end = Eigen::Vector3f(0, 0.25f, 0);
  s.camera.look_start = s.camera.look_end = Eigen::Vector3f(0, 0.25f, 2.5f);
  s.noise.enabled = noise;
  return s;
}

}  // namespace

TEST(SynthPresets, ThirteenNamedSequencesOneWithoutBag) {
  const auto names = presetNames();
  ASSERT_EQ(names.size(), 13u);
  EXPECT_EQ(names.front(), "seg01-far");
  int without = 0;
  for (const auto& n : names) {
    const SequenceSpec s = preset(n);
    EXPECT_EQ(s.name, n);
    EXPECT_FALSE(s.description.empty());
    EXPECT_EQ(s.frames, 30);
    if (s.bags.empty()) ++without;
  }
  EXPECT_EQ(without, 1);
  EXPECT_THROW(preset("seg99-nothing"), std::invalid_argument);
}

TEST(SynthGenerator, SameSeedSameBytesOtherSeedDifferent) {
  SequenceSpec spec = preset("seg08-multicolor");
  spec.frames = 4;
  const SequenceGenerator a(spec, 7), b(spec, 7), c(spec, 8);
  ASSERT_EQ(a.size(), 4);
  // Out of order on purpose: a frame depends only on (spec, seed, index).
  const SynthFrame a3 = a.render(3), a0 = a.render(0);
  const SynthFrame b0 = b.render(0), b3 = b.render(3);
  EXPECT_TRUE(sameBytes(a0.frame.color, b0.frame.color));
  EXPECT_TRUE(sameBytes(a0.frame.depth, b0.frame.depth));
  EXPECT_TRUE(sameBytes(a3.frame.color, b3.frame.color));
  EXPECT_TRUE(sameBytes(a3.frame.depth, b3.frame.depth));
  ASSERT_EQ(a0.labels.size(), b0.labels.size());
  for (size_t i = 0; i < a0.labels.size(); ++i) EXPECT_EQ(a0.labels[i].box, b0.labels[i].box);
  const SynthFrame c0 = c.render(0);
  EXPECT_FALSE(sameBytes(a0.frame.color, c0.frame.color));
  EXPECT_FALSE(sameBytes(a0.frame.depth, c0.frame.depth));
  EXPECT_FALSE(sameBytes(a0.frame.color, a3.frame.color));  // the camera moves
  EXPECT_THROW(a.render(4), std::out_of_range);
}

TEST(SynthGenerator, FrameContract) {
  SequenceSpec spec = preset("seg09-floor");
  spec.frames = 2;
  const SequenceGenerator g(spec, 1);
  const SynthFrame f = g.render(1);
  EXPECT_EQ(f.frame.color.type(), CV_8UC3);
  EXPECT_EQ(f.frame.depth.type(), CV_16UC1);
  EXPECT_EQ(f.frame.color.cols, 640);
  EXPECT_EQ(f.frame.color.rows, 480);
  EXPECT_EQ(f.frame.camera.fx, 525.0);
  EXPECT_EQ(f.frame.camera.cx, 319.5);
  EXPECT_EQ(f.frame.seq, 1);
  EXPECT_EQ(f.frame.utime - spec.start_utime, 33333);
  // A red bag: inside its box the colour is red-dominant on average (RGB order).
  ASSERT_EQ(f.labels.size(), 1u);
  EXPECT_EQ(f.labels[0].label, "backpack");
  const cv::Scalar mean = cv::mean(f.frame.color, f.bag_ids > 0);
  EXPECT_GT(mean[0], 1.5 * mean[1]);
  EXPECT_GT(mean[0], 1.5 * mean[2]);
}

TEST(SynthGenerator, LabelBoxIsTheBagsVisiblePixelsAndDepthMatchesGeometry) {
  const SequenceGenerator g(oneBag(false), 3);
  const SynthFrame f = g.render(0);
  ASSERT_EQ(f.labels.size(), 1u);
  const cv::Rect box = f.labels[0].box;
  // The box is exactly the bounding box of the bag's pixels.
  std::vector<cv::Point> pts;
  cv::findNonZero(f.bag_ids, pts);
  ASSERT_GT(pts.size(), 2000u);  // 0.32 x 0.44 m at 2.35 m: ~70 x 100 px
  EXPECT_EQ(cv::boundingRect(pts), box);
  // It lies where the bag was placed: the projection of the bag's extent (x +-0.2 m, y 0..0.5 m, z ~2.35 m).
  const double z_front = 2.5 - 0.16;
  EXPECT_NEAR(box.x + box.width / 2.0, 319.5, 3.0);
  EXPECT_GT(box.width, 525 * 0.28 / 2.6);
  EXPECT_LT(box.width, 525 * 0.4 / z_front);
  EXPECT_NEAR(box.y + box.height, 239.5 + 525 * 0.25 / z_front, 6.0);  // bottom edge: the floor contact
  // Every bag pixel back-projects into the bag's volume.
  for (const cv::Point& p : pts) {
    const float z = f.true_depth.at<float>(p);
    ASSERT_GT(z, 2.5f - 0.25f) << p;
    ASSERT_LT(z, 2.5f + 0.2f);
    const float y = 0.25f - static_cast<float>((p.y - 239.5) * z / 525.0);  // world height
    ASSERT_GT(y, -0.01f);
    ASSERT_LT(y, 0.5f);
  }
  // The front centre of the body at the camera's height: z = 2.5 - c (1 + bulge) = 2.5 - 0.11 * 1.45.
  EXPECT_NEAR(f.true_depth.at<float>(240, 320), 2.5 - 0.11 * 1.45, 0.012);
  EXPECT_EQ(f.frame.depth.at<uint16_t>(240, 320), static_cast<uint16_t>(std::lround(f.true_depth.at<float>(240, 320) * 1000)));
  // The floor in front of the bag: a level camera 0.25 m up sees it at z = 0.25 * fy / (v - cy).
  EXPECT_NEAR(f.true_depth.at<float>(400, 100), 0.25 * 525 / (400 - 239.5), 0.01);
}

TEST(SynthGenerator, NoisyDepthOnTheBagMatchesTheGeometry) {
  const SequenceSpec spec = oneBag(true);
  const SequenceGenerator g(spec, 3);
  const SynthFrame f = g.render(0);
  ASSERT_EQ(f.labels.size(), 1u);
  // The depth image is shifted by the misregistration; compare bag pixels with their shifted partner.
  std::vector<float> truth, measured;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      if (!f.bag_ids.at<uint8_t>(y, x)) continue;
      const int xs = x + spec.noise.misregistration_dx, ys = y + spec.noise.misregistration_dy;
      if (xs >= 640 || ys >= 480) continue;
      const uint16_t d = f.frame.depth.at<uint16_t>(ys, xs);
      if (!d) continue;
      truth.push_back(f.true_depth.at<float>(y, x));
      measured.push_back(d / 1000.0f);
    }
  ASSERT_GT(measured.size(), 1500u);  // most of the bag has depth (edges may drop)
  auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  EXPECT_NEAR(median(measured), median(truth), 3 * spec.noise.sigmaAt(2.4));
}

TEST(SynthGenerator, TinyOrHiddenBagsGetNoLabel) {
  SequenceSpec spec = oneBag(false);
  spec.min_visible_pixels = 1000000;
  EXPECT_TRUE(SequenceGenerator(spec, 1).render(0).labels.empty());
  SequenceSpec empty = preset("seg13-empty");
  empty.frames = 2;
  const SynthFrame f = SequenceGenerator(empty, 1).render(1);
  EXPECT_TRUE(f.labels.empty());
  EXPECT_EQ(cv::countNonZero(f.bag_ids), 0);
}

TEST(SynthGenerator, PhotoTextureAppearsOnTheBag) {
  SequenceSpec spec = oneBag(false);
  spec.photo = cv::Mat(64, 64, CV_8UC3, cv::Scalar(0, 255, 0));  // pure green (RGB)
  spec.bags[0].use_photo = true;
  const SynthFrame f = SequenceGenerator(spec, 1).render(0);
  const cv::Vec3b centre = f.frame.color.at<cv::Vec3b>(236, 320);
  EXPECT_GT(centre[1], 2 * centre[0]);
  EXPECT_GT(centre[1], 2 * centre[2]);
}

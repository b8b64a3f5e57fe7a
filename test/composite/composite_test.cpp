// The composite library on small synthetic inputs where the answer is known.
#include <gtest/gtest.h>

#include <cmath>

#include "rgbd/composite/paste.hpp"
#include "rgbd/composite/plane_fit.hpp"
#include "rgbd/composite/random.hpp"
#include "scene.hpp"

using namespace rgbd::composite;
using rgbd::composite::test::floorScene;
using rgbd::composite::test::floorUp;
using rgbd::composite::test::redCutout;

namespace {

double angleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(static_cast<double>(a.normalized().dot(b.normalized())), -1.0, 1.0)) * 180.0 / M_PI;
}

SupportPlane fitOrDie(const rgbd::RgbdFrame& f) {
  std::string why;
  auto p = fitSupportPlane(f.depth, f.camera, PlaneFitOptions{}, &why);
  EXPECT_TRUE(p.has_value()) << why;
  return p ? *p : SupportPlane{};
}

}  // namespace

TEST(PlaneFit, FindsTheFloorNotTheLargerWall) {
  // The wall covers the top 260 rows (more pixels than the floor) but faces the camera: 90 deg off up.
  const auto f = floorScene(1.2, 45, 260, 2.0);
  const SupportPlane p = fitOrDie(f);
  EXPECT_LT(angleDeg(p.normal, floorUp(45)), 1.0);
  EXPECT_NEAR(p.offset, 1.2, 0.02);  // the camera's height above the floor
  EXPECT_NEAR(p.tilt_deg, 45, 1.0);
  EXPECT_EQ(p.inliers.at<uint8_t>(100, 320), 0);  // wall
  EXPECT_EQ(p.inliers.at<uint8_t>(400, 320), 255);  // floor
}

TEST(PlaneFit, RefusesAFrameWithoutAPlaneNearUp) {
  std::string why;
  const auto wall = floorScene(1.2, 45, 480, 2.0);  // nothing but a wall facing the camera
  EXPECT_FALSE(fitSupportPlane(wall.depth, wall.camera, PlaneFitOptions{}, &why));
  EXPECT_NE(why.find("no plane within 55 deg"), std::string::npos) << why;
  const auto steep = floorScene(1.2, 80, 0);  // floor seen from above at 80 deg: tilt 80 > 55
  EXPECT_FALSE(fitSupportPlane(steep.depth, steep.camera, PlaneFitOptions{}, &why));
  rgbd::RgbdFrame empty = floorScene();
  empty.depth.setTo(0);
  EXPECT_FALSE(fitSupportPlane(empty.depth, empty.camera, PlaneFitOptions{}, &why));
  EXPECT_NE(why.find("valid depth"), std::string::npos) << why;
  cv::Mat wrong(10, 10, CV_32FC1);
  EXPECT_FALSE(fitSupportPlane(wrong, empty.camera, PlaneFitOptions{}, &why));
  EXPECT_NE(why.find("CV_16UC1"), std::string::npos) << why;
}

TEST(Composite, StandsOnThePlaneWithItsHeight) {
  const auto f = floorScene(1.2, 45);
  const SupportPlane plane = fitOrDie(f);
  Pose pose;
  pose.contact_px = {320, 360};
  pose.height_m = 0.5;
  pose.thickness_m = 0.2;
  std::string why;
  const auto c = renderComposite(f, plane, redCutout(), pose, CompositeOptions{}, 7, &why);
  ASSERT_TRUE(c) << why;
  // Every point of the object is above the floor; the lowest reach it; the highest is ~0.5 m up.
  double lowest = 1e9, highest = -1e9;
  int below = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const float z = c->object_m.at<float>(v, u);
      if (z <= 0) continue;
      const double h = plane.height(f.camera.backProject(u, v, z));
      below += h < -0.01;
      lowest = std::min(lowest, h);
      highest = std::max(highest, h);
    }
  EXPECT_EQ(below, 0);
  EXPECT_LT(lowest, 0.03);
  EXPECT_NEAR(highest, 0.5, 0.03);
  // The bulge: the centre is nearer than the billboard's edge by up to the thickness.
  const cv::Rect box = c->placement.box;
  const float centre = c->object_m.at<float>(box.y + box.height / 2, box.x + box.width / 2);
  const float edge = c->object_m.at<float>(box.y + box.height / 2, box.x + 1);
  EXPECT_GT(edge - centre, 0.05);
  EXPECT_LT(edge - centre, 0.2 / std::cos(M_PI / 4) + 0.02);  // thickness is horizontal; seen 45 deg down
  EXPECT_NEAR(c->placement.distance_m, f.depth.at<uint16_t>(360, 320) / 1000.0, 0.01);
}

TEST(Composite, LabelIsTheBoxOfTheVisiblePixelsAndNearerRealSurfacesHideIt) {
  auto f = floorScene(1.2, 45);
  const SupportPlane plane = fitOrDie(f);
  Pose pose;
  pose.contact_px = {320, 400};
  const auto open = renderComposite(f, plane, redCutout(), pose, CompositeOptions{}, 3, nullptr);
  ASSERT_TRUE(open);
  // A real post 0.6 m in front of the contact point hides the left half of the backpack.
  const cv::Rect full = open->placement.box;
  const int split_u = full.x + full.width / 2;
  const cv::Rect post(0, 0, split_u, 480);
  f.depth(post).setTo(static_cast<uint16_t>(std::lround((open->placement.distance_m - 0.6) * 1000)));
  std::string why;
  const auto hidden = renderComposite(f, plane, redCutout(), pose, CompositeOptions{}, 3, &why);
  ASSERT_TRUE(hidden) << why;
  EXPECT_EQ(cv::countNonZero(hidden->visible(post)), 0);
  EXPECT_EQ(hidden->placement.box, cv::boundingRect(hidden->visible));
  EXPECT_EQ(hidden->placement.box.x, split_u);
  EXPECT_NEAR(hidden->placement.visible_fraction, 0.5, 0.1);
  // Behind the post the frame is the real one, colour and depth.
  cv::Mat diff;
  cv::absdiff(hidden->frame.depth(post), f.depth(post), diff);
  EXPECT_EQ(cv::countNonZero(diff), 0);
  cv::absdiff(hidden->frame.color(post), f.color(post), diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0);
  // Where it shows, the colour is the cut-out's red and the depth is the object's (or dropped).
  const cv::Rect right(split_u + 3, full.y + full.height / 3, full.width / 4, full.height / 3);
  const cv::Scalar mean = cv::mean(hidden->frame.color(right));
  EXPECT_GT(mean[0], mean[1] + 60);
  int near_object = 0, total = 0;
  for (int v = right.y; v < right.br().y; ++v)
    for (int u = right.x; u < right.br().x; ++u) {
      const uint16_t mm = hidden->frame.depth.at<uint16_t>(v, u);
      const float z = hidden->object_m.at<float>(v, u);
      ++total;
      near_object += mm > 0 && std::abs(mm / 1000.0 - z) < 0.03;
    }
  EXPECT_GT(near_object, total * 9 / 10);
  // Hidden more than 60 %: refused.
  f.depth(cv::Rect(0, 0, full.x + full.width * 3 / 4, 480)).setTo(500);
  EXPECT_FALSE(renderComposite(f, plane, redCutout(), pose, CompositeOptions{}, 3, &why));
  EXPECT_NE(why.find("hidden"), std::string::npos) << why;
}

TEST(Composite, RefusesPlacementsOffTheImageOrTooSmall) {
  const auto f = floorScene(1.2, 45);
  const SupportPlane plane = fitOrDie(f);
  std::string why;
  Pose edge;
  edge.contact_px = {2, 400};  // half the backpack would be left of the image
  EXPECT_FALSE(renderComposite(f, plane, redCutout(), edge, CompositeOptions{}, 1, &why));
  EXPECT_NE(why.find("image"), std::string::npos) << why;
  Pose tiny;
  tiny.contact_px = {320, 400};
  tiny.height_m = 0.01;
  EXPECT_FALSE(renderComposite(f, plane, redCutout(), tiny, CompositeOptions{}, 1, &why));
  EXPECT_NE(why.find("too small"), std::string::npos) << why;
}

// A photo that would be enlarged more than max_upscale (its resolution counted) is refused; smaller is not.
TEST(Composite, MaxUpscaleRefusesEnlargingASmallPhoto) {
  const auto f = floorScene(1.2, 45);
  const SupportPlane plane = fitOrDie(f);
  Pose pose;
  pose.contact_px = {320, 400};
  CompositeOptions o;
  BackpackCutout cut = redCutout();
  std::string why;
  ASSERT_TRUE(renderComposite(f, plane, cut, pose, o, 1, &why)) << why;
  o.max_upscale = 2.0;
  cut.resolution = 8;  // as if each photo pixel were 8 cut-out pixels: far more than 2x
  EXPECT_FALSE(renderComposite(f, plane, cut, pose, o, 1, &why));
  EXPECT_NE(why.find("upscaled"), std::string::npos) << why;
  cut.resolution = 0.01;  // a photo far larger than the bag on screen
  EXPECT_TRUE(renderComposite(f, plane, cut, pose, o, 1, &why)) << why;
}

TEST(Composite, SameSeedSameBytesOtherSeedOtherFrame) {
  const auto f = floorScene(1.2, 45);
  const SupportPlane plane = fitOrDie(f);
  const auto a = compositeBackpack(f, plane, redCutout(), CompositeOptions{}, 11, nullptr);
  const auto b = compositeBackpack(f, plane, redCutout(), CompositeOptions{}, 11, nullptr);
  const auto c = compositeBackpack(f, plane, redCutout(), CompositeOptions{}, 12, nullptr);
  ASSERT_TRUE(a && b && c);
  cv::Mat d;
  cv::absdiff(a->frame.depth, b->frame.depth, d);
  EXPECT_EQ(cv::countNonZero(d), 0);
  cv::absdiff(a->frame.color, b->frame.color, d);
  EXPECT_EQ(cv::countNonZero(d.reshape(1)), 0);
  cv::absdiff(a->frame.depth, c->frame.depth, d);
  EXPECT_GT(cv::countNonZero(d), 0);
  EXPECT_NE(seedFor(1, "learn1", 0), seedFor(1, "learn1", 1));
  EXPECT_NE(seedFor(1, "learn1", 0), seedFor(2, "learn1", 0));
  EXPECT_EQ(seedFor(1, "learn1", 0), seedFor(1, "learn1", 0));
}

TEST(Composite, KinectDepthIsQuantisedInDisparity) {
  const auto f = floorScene(1.2, 30);
  const SupportPlane plane = fitOrDie(f);
  Pose pose;
  pose.contact_px = {320, 250};  // ~2.4 m away: the 1/8-px disparity step is ~2.3 cm there
  const auto c = renderComposite(f, plane, redCutout(), pose, CompositeOptions{}, 5, nullptr);
  ASSERT_TRUE(c);
  const double fb = f.camera.fx * 0.075;
  int on_step = 0, n = 0, dropped = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      if (!c->visible.at<uint8_t>(v, u)) continue;
      const uint16_t mm = c->frame.depth.at<uint16_t>(v, u);
      if (mm == 0) {
        ++dropped;
        continue;
      }
      const double k = fb / (mm / 1000.0) / 0.125;  // disparity in steps: an integer up to mm rounding
      ++n;
      on_step += std::abs(k - std::round(k)) < 0.04;
    }
  ASSERT_GT(n, 100);
  EXPECT_GT(on_step, n * 95 / 100);
  EXPECT_GT(dropped, 0);
  EXPECT_LT(dropped, (n + dropped) / 4);
}

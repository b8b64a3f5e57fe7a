// Pixels of the viewer's pictures on a synthetic frame whose answer is known (scene.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "rgbd/viewer/render.hpp"
#include "scene.hpp"
#include "test_support.hpp"

using namespace rgbd;
using namespace rgbd::viewer;
using namespace rgbd::viewer::test;

namespace {

bool isRedDominated(const cv::Vec3b& c) { return c[0] > 150 && c[1] < 60 && c[2] < 60; }

const Eigen::Vector3f kBestCentroid(0.3f, -0.2f, 2.5f);

}  // namespace

TEST(SegmentColor, StableDistinctAndNeverRed) {
  EXPECT_EQ(segmentColor(0), cv::Vec3b(0, 0, 0));
  std::set<std::tuple<int, int, int>> seen;
  for (int id = 1; id <= 300; ++id) {
    const cv::Vec3b c = segmentColor(id);
    EXPECT_EQ(c, segmentColor(id));  // same id, same colour
    EXPECT_FALSE(isRedDominated(c)) << "id " << id;
    EXPECT_GT(std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]}), 40) << "id " << id << " is greyish";
    seen.insert({c[0], c[1], c[2]});
  }
  EXPECT_GT(seen.size(), 290u);
}

TEST(Overlay, SegmentBoxesInTheirColoursBestThickRedOthersThin) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  const DetectionList d = makeDetections(f, kBestCentroid);
  const std::vector<BoxLabel> truth = {{cv::Rect(10, 170, 40, 40), "backpack"}};
  const OverlayOptions o;
  const cv::Mat img = renderOverlay(f, &s, &d, truth, o);
  ASSERT_EQ(img.size(), f.color.size());
  ASSERT_EQ(img.type(), CV_8UC3);

  // Segment 3's outline on all four sides, its inside untouched.
  const cv::Vec3b c3 = segmentColor(3), c7 = segmentColor(7);
  EXPECT_EQ(img.at<cv::Vec3b>(100, kBoxA.x), c3);
  EXPECT_EQ(img.at<cv::Vec3b>(100, kBoxA.x + kBoxA.width - 1), c3);
  EXPECT_EQ(img.at<cv::Vec3b>(kBoxA.y, 70), c3);
  EXPECT_EQ(img.at<cv::Vec3b>(kBoxA.y + kBoxA.height - 1, 70), c3);
  EXPECT_EQ(img.at<cv::Vec3b>(100, 70), cv::Vec3b(200, 180, 40));
  EXPECT_EQ(img.at<cv::Vec3b>(100, kBoxB.x), c7);
  EXPECT_EQ(img.at<cv::Vec3b>(kBoxB.y + kBoxB.height - 1, 235), c7);
  // The best detection: red, 3 pixels thick (1 either side of its edge).
  for (int dx : {-1, 0, 1}) EXPECT_EQ(img.at<cv::Vec3b>(100, kBestBox.x + dx), o.best_color) << dx;
  EXPECT_EQ(img.at<cv::Vec3b>(100, kBestBox.x + 3), kBackground);
  // Its caption: a red strip above the box carrying light text (red is dark).
  int red = 0, light = 0;
  for (int y = 0; y < kBestBox.y - 1; ++y)
    for (int x = kBestBox.x; x < kBestBox.x + 60; ++x) {
      const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
      red += c == o.best_color;
      light += c[1] > 150 && c[2] > 150;
    }
  EXPECT_GT(red, 200);
  EXPECT_GT(light, 20);
  // The caption is wider than the room right of the box: it moves left to stay inside the picture.
  EXPECT_EQ(img.at<cv::Vec3b>(kBestBox.y - 3, kBestBox.x - 10), o.best_color);
  EXPECT_EQ(img.at<cv::Vec3b>(kBestBox.y - 3, kWidth - 1), o.best_color);
  // The other hypothesis: white, 1 pixel, dotted (half its edge drawn).
  int white = 0;
  for (int y = kOtherBox.y; y < kOtherBox.y + kOtherBox.height; ++y) {
    white += img.at<cv::Vec3b>(y, kOtherBox.x) == o.hypothesis_color;
    if (y > kOtherBox.y && y < kOtherBox.y + kOtherBox.height - 1) {  // off the top and bottom edges
      EXPECT_EQ(img.at<cv::Vec3b>(y, kOtherBox.x + 1), kBackground) << y;
    }
  }
  EXPECT_GT(white, kOtherBox.height * 3 / 10);
  EXPECT_LT(white, kOtherBox.height * 7 / 10);
  // Ground truth: dashed green, the first dash starting at the corner, gaps in between.
  EXPECT_EQ(img.at<cv::Vec3b>(172, 10), o.truth_color);
  int green = 0;
  for (int y = 170; y < 210; ++y) green += img.at<cv::Vec3b>(y, 10) == o.truth_color;
  EXPECT_GT(green, 15);
  EXPECT_LT(green, 40);
}

TEST(Overlay, AHypothesisOnItsSegmentsBoxLeavesTheSegmentColourVisible) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  DetectionList d = makeDetections(f, kBestCentroid);
  d.detections[0].box = kBoxA;  // the other hypothesis exactly on segment 3's box
  const OverlayOptions o;
  const cv::Mat img = renderOverlay(f, &s, &d, {}, o);
  int white = 0, segment = 0;
  for (int y = kBoxA.y; y < kBoxA.y + kBoxA.height; ++y) {
    white += img.at<cv::Vec3b>(y, kBoxA.x) == o.hypothesis_color;
    segment += img.at<cv::Vec3b>(y, kBoxA.x) == segmentColor(3);
  }
  EXPECT_GT(white, 20);
  EXPECT_GT(segment, 20);
}

TEST(Labels, FalseColoursMatchIdsAtFrameSize) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  const cv::Mat img = renderLabels(s, f.color.size());
  ASSERT_EQ(img.size(), f.color.size());
  EXPECT_EQ(img.at<cv::Vec3b>(100, 70), segmentColor(3));
  EXPECT_EQ(img.at<cv::Vec3b>(kBoxA.y, kBoxA.x), segmentColor(3));  // step 2 maps back without a shift
  EXPECT_EQ(img.at<cv::Vec3b>(kBoxA.y - 1, kBoxA.x), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(100, 235), segmentColor(7));
  EXPECT_EQ(img.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 0));
  // Every pixel is one of the three colours, and each pixel's colour is its label's.
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      ASSERT_EQ(img.at<cv::Vec3b>(v, u), segmentColor(s.labels.at<uint16_t>(v / 2, u / 2))) << u << "," << v;
}

TEST(CloudView, FromTheRealCameraTheSphereLandsWhereTheCameraProjectsTheCentroid) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  const Eigen::Vector3f centroid = f.camera.backProject(235, 100, 1.9);  // just in front of box B
  const DetectionList d = makeDetections(f, centroid);
  CloudViewOptions o;
  o.yaw_deg = 0;
  o.pitch_deg = 0;
  o.target = Eigen::Vector3f(0, 0, 2);  // on the optical axis, 2 m away: the virtual camera is the real one
  o.distance = 2;
  o.depth_shading = 0;
  o.normal_shading = 0;  // flat colours, to compare exactly
  o.sphere_radius = 0.05;
  const cv::Mat img = renderCloudView(f, &s, &d, o);
  ASSERT_EQ(img.size(), cv::Size(kWidth, kHeight));
  EXPECT_EQ(img.at<cv::Vec3b>(100, 235), cv::Vec3b(255, 0, 0));
  // 5 cm at 1.9 m with f = 300 is a radius of 7.9 pixels: red inside, segment 7 outside.
  EXPECT_TRUE(isRedDominated(img.at<cv::Vec3b>(100, 235 + 6)));
  EXPECT_EQ(img.at<cv::Vec3b>(100, 235 + 10), segmentColor(7));
  // Points where the camera saw them: box A in its colour, the unsegmented wall grey.
  EXPECT_EQ(img.at<cv::Vec3b>(100, 70), segmentColor(3));
  EXPECT_EQ(img.at<cv::Vec3b>(20, 20), cv::Vec3b(128, 128, 128));
}

TEST(CloudView, TurnedNinetyDegreesTheSphereLandsWhereGeometrySays) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  const DetectionList d = makeDetections(f, kBestCentroid);
  CloudViewOptions o;
  o.yaw_deg = 90;  // viewpoint at (2, 0, 2), looking along -x; its right is +z, its down +y
  o.pitch_deg = 0;
  o.target = Eigen::Vector3f(0, 0, 2);
  o.distance = 2;
  o.sphere_radius = 0.05;  // 8.8 pixels at 1.7 m
  const cv::Mat img = renderCloudView(f, &s, &d, o);
  // (0.3, -0.2, 2.5) - (2, 0, 2) = (-1.7, -0.2, 0.5): x_v = 0.5, y_v = -0.2, z_v = 1.7.
  const int u = cvRound(300 * 0.5 / 1.7 + 159.5), v = cvRound(300 * -0.2 / 1.7 + 119.5);  // (247.7, 84.2)
  EXPECT_EQ(img.at<cv::Vec3b>(v, u), cv::Vec3b(255, 0, 0));
  // Nothing red anywhere far from it.
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      if (std::hypot(x - u, y - v) > 12) {
        ASSERT_FALSE(isRedDominated(img.at<cv::Vec3b>(y, x))) << x << "," << y;
      }
}

TEST(CloudView, TheTargetLandsAtThePrincipalPointFromAnyViewpoint) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  const Eigen::Vector3f target(0.1f, -0.1f, 2.2f);
  const DetectionList d = makeDetections(f, target);
  for (const auto& [yaw, pitch] : {std::pair{30.0, 20.0}, std::pair{-45.0, 10.0}, std::pair{120.0, 60.0}}) {
    CloudViewOptions o;
    o.yaw_deg = yaw;
    o.pitch_deg = pitch;
    o.target = target;
    const VirtualCamera cam = makeVirtualCamera(f, o);
    EXPECT_NEAR((cam.position - target).norm(), target.norm(), 1e-4);  // distance 0 = the real camera's
    EXPECT_NEAR((cam.rotation * cam.rotation.transpose() - Eigen::Matrix3f::Identity()).norm(), 0, 1e-5);
    // Raised means smaller y (the optical frame's y points down).
    EXPECT_LT(cam.position.y(), target.y());
    const cv::Mat img = renderCloudView(f, &s, &d, o);
    // (159.5, 119.5) rounds to (160, 120), half a pixel off the centre: nearly full red.
    const cv::Vec3b c = img.at<cv::Vec3b>(120, 160);
    EXPECT_GE(c[0], 245) << yaw << " " << pitch;
    EXPECT_EQ(c[1], 0);
    EXPECT_EQ(c[2], 0);
  }
}

TEST(CloudView, NormalShadingLightsSurfacesFacingTheViewpoint) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  CloudViewOptions o;
  o.yaw_deg = 0;
  o.pitch_deg = 0;
  o.depth_shading = 0;
  o.normal_shading = 1.0;
  o.target = Eigen::Vector3f(0, 0, 2);
  o.distance = 2;
  // Box A faces the viewpoint (normal along the line of sight near the axis): almost full colour.
  const cv::Mat front = renderCloudView(f, &s, nullptr, o);
  const cv::Vec3b c3 = segmentColor(3), seen = front.at<cv::Vec3b>(100, 70);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(seen[k], c3[k], 0.1 * c3[k] + 1) << k;
  // Seen from 60 degrees aside the same face is darker: |cos 60| = 0.5 of the light.
  o.yaw_deg = 60;
  const Eigen::Vector3f box_a = f.camera.backProject(70, 100, 1.5);
  const VirtualCamera cam = makeVirtualCamera(f, o);
  double u, v, z;
  ASSERT_TRUE(cam.project(box_a, u, v, z));
  const cv::Vec3b side = renderCloudView(f, &s, nullptr, o).at<cv::Vec3b>(cvRound(v), cvRound(u));
  const int brightest = std::max({side[0], side[1], side[2]}), full = std::max({c3[0], c3[1], c3[2]});
  EXPECT_LT(brightest, 0.8 * full);
  EXPECT_GT(brightest, 0.2 * full);
}

TEST(CloudView, ImageOnlyDetectionFallsBackToTheDepthInItsBox) {
  const RgbdFrame f = makeFrame();
  DetectionList d;
  Detection det;
  det.method = DetectionMethod::kImageOnly;
  det.box = kBoxB;  // centroid NaN, segment 0
  d.detections = {det};
  d.best = 0;
  const Eigen::Vector3f m = markerPosition(f, nullptr, &d);
  ASSERT_TRUE(m.allFinite());
  EXPECT_NEAR(m.z(), 2.0, 1e-3);
  double u, v;
  ASSERT_TRUE(f.camera.project(m, u, v));
  EXPECT_NEAR(u, kBoxB.x + kBoxB.width / 2.0, 1e-3);
  EXPECT_NEAR(v, kBoxB.y + kBoxB.height / 2.0, 1e-3);
}

TEST(Panel, NoSegmentsNoDetectionsRendersGreyCloudAndBlackLabels) {
  const RgbdFrame f = makeFrame();
  Segmentation empty;
  empty.seq = f.seq;
  DetectionList none;
  none.seq = f.seq;
  PanelOptions o;
  o.cloud_options.depth_shading = 0;
  o.cloud_options.normal_shading = 0;
  for (const DetectionList* d : {static_cast<const DetectionList*>(nullptr), static_cast<const DetectionList*>(&none)}) {
    const cv::Mat panel = renderPanel(f, &empty, d, {}, o);
    ASSERT_EQ(panel.type(), CV_8UC3);
    ASSERT_EQ(panel.cols, 3 * kWidth);
    ASSERT_GT(panel.rows, kHeight);
    const int top = panel.rows - kHeight;
    const cv::Mat labels = panel(cv::Rect(kWidth, top, kWidth, kHeight));
    EXPECT_EQ(cv::countNonZero(labels.reshape(1)), 0);
    const cv::Mat cloud = panel(cv::Rect(2 * kWidth, top, kWidth, kHeight));
    int grey = 0, red = 0;
    for (int y = 0; y < cloud.rows; ++y)
      for (int x = 0; x < cloud.cols; ++x) {
        grey += cloud.at<cv::Vec3b>(y, x) == cv::Vec3b(128, 128, 128);
        red += isRedDominated(cloud.at<cv::Vec3b>(y, x));
      }
    EXPECT_GT(grey, kWidth * kHeight / 4);
    EXPECT_EQ(red, 0);
  }
  // Nothing at all: no segmentation object, an empty depth image.
  RgbdFrame bare = makeFrame();
  bare.depth.release();
  const cv::Mat panel = renderPanel(bare, nullptr, nullptr, {}, o);
  EXPECT_EQ(panel.cols, 3 * kWidth);
}

TEST(Panel, ViewsSideBySideAndWrittenAsBgr) {
  const RgbdFrame f = makeFrame();
  const Segmentation s = makeSegmentation(f);
  const DetectionList d = makeDetections(f, kBestCentroid);
  PanelOptions o;
  o.caption = false;
  o.cloud = false;
  const cv::Mat panel = renderPanel(f, &s, &d, {}, o);
  ASSERT_EQ(panel.size(), cv::Size(2 * kWidth, kHeight));
  EXPECT_EQ(panel.at<cv::Vec3b>(100, kWidth + 70), segmentColor(3));
  const cv::Mat bgr = toBgr(panel);
  const cv::Vec3b c = segmentColor(3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(100, kWidth + 70), cv::Vec3b(c[2], c[1], c[0]));
}

// The real TUM frame (Kinect depth, holes and all): seen from the real camera,
// every labelled point lands on its own pixel in its segment's colour.
TEST(CloudView, RealTumFrameFromTheRealCameraReproducesTheLabelImage) {
  RGBD_REQUIRE_SHARED_DATA(color_path, "tum/TUM_color.png");
  RGBD_REQUIRE_SHARED_DATA(depth_path, "tum/TUM_depth.png");
  RgbdFrame f;  // the default camera is TUM's: fx = fy = 525, cx = 319.5, cy = 239.5
  cv::cvtColor(cv::imread(color_path, cv::IMREAD_COLOR), f.color, cv::COLOR_BGR2RGB);
  f.depth = depthToMillimetres(cv::imread(depth_path, cv::IMREAD_UNCHANGED), 5000.0);
  ASSERT_EQ(f.depth.size(), cv::Size(640, 480));
  // A stand-in segmentation: 0.5 m depth bands, label = band + 1.
  Segmentation s;
  s.labels = cv::Mat(f.depth.size(), CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u)
      if (const uint16_t d = f.depth.at<uint16_t>(v, u); d > 0) s.labels.at<uint16_t>(v, u) = 1 + d / 500;
  CloudViewOptions o;
  o.yaw_deg = 0;
  o.pitch_deg = 0;  // the default target is on the optical axis at the real camera's distance
  o.point_step = 1;
  o.depth_shading = 0;
  o.normal_shading = 0;
  const VirtualCamera cam = makeVirtualCamera(f, o);
  EXPECT_NEAR(cam.position.norm(), 0, 1e-5);
  const cv::Mat img = renderCloudView(f, &s, nullptr, o);
  int checked = 0, same = 0;
  for (int v = 1; v < 479 - 20; ++v)  // the bottom rows carry the caption
    for (int u = 1; u < 639; ++u) {
      const int id = s.labels.at<uint16_t>(v, u);
      if (id == 0 || f.depth.at<uint16_t>(v, u) > 10000) continue;
      bool interior = true;  // away from label edges, where a neighbour's splat may cover it
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) interior &= s.labels.at<uint16_t>(v + dv, u + du) == id;
      if (!interior) continue;
      ++checked;
      same += img.at<cv::Vec3b>(v, u) == segmentColor(id);
    }
  EXPECT_GT(checked, 200000);
  EXPECT_GE(same, 0.999 * checked) << same << " of " << checked;  // all of them here
}

// The detector on scenes built here, where the answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "test_images.hpp"
#include "test_support.hpp"

namespace {

using rgbd::Detection;
using rgbd::DetectionMethod;

rgbd::Prototype syntheticPrototype(unsigned seed = 11, cv::Size size = {96, 128}) {
  rgbd::Prototype p;
  p.name = "synthetic";
  p.image = rgbd::detector_test::texturedImage(size, seed);
  return p;
}

rgbd::Segment segmentAt(int id, cv::Rect box, float radius = 0.15f) {
  rgbd::Segment s;
  s.id = id;
  s.bbox = box;
  s.radius = radius;
  s.num_points = box.area();
  s.centroid = Eigen::Vector3f(0.1f * id, 0.0f, 1.5f);
  return s;
}

rgbd::DetectorParams nativeSizeParams() {
  rgbd::DetectorParams p;
  // The report's four, multi-scale deciding (whitened_test.cpp tests whitened-hog).
  p.methods = {DetectionMethod::kMultiScale, DetectionMethod::kSingleScale, DetectionMethod::kTargetScaling,
               DetectionMethod::kImageOnly};
  p.prototype_max_side = 0;  // the synthetic prototype at its own 96x128
  return p;
}

// A 640x480 scene: smooth background, the prototype pasted at `at`, a different
// textured object elsewhere; segments on both.
struct PastedScene {
  cv::Mat color;
  rgbd::Segmentation segmentation;
  cv::Rect truth;
};

PastedScene pastedScene(const rgbd::Prototype& p, cv::Point at) {
  PastedScene s;
  s.color = rgbd::detector_test::smoothBackground({640, 480});
  s.truth = cv::Rect(at, p.image.size());
  p.image.copyTo(s.color(s.truth));
  const cv::Rect distractor(440, 300, 120, 120);
  rgbd::detector_test::texturedImage(distractor.size(), 99).copyTo(s.color(distractor));
  s.segmentation.frame_width = 640;
  s.segmentation.frame_height = 480;
  s.segmentation.segments = {segmentAt(1, distractor), segmentAt(2, s.truth)};
  return s;
}

double centreDistance(const Detection& d, const cv::Rect& r) {
  const cv::Point2f c = d.center();
  return std::hypot(c.x - (r.x + r.width * 0.5), c.y - (r.y + r.height * 0.5));
}

TEST(Detector, PastedPrototypeIsFoundByEveryScheme) {
  const rgbd::Prototype proto = syntheticPrototype();
  for (const cv::Point at : {cv::Point(200, 160), cv::Point(203, 157)}) {  // on and off the cell grid
    const PastedScene scene = pastedScene(proto, at);
    rgbd::HogDetector detector(nativeSizeParams());
    detector.setPrototypes({proto});
    const rgbd::DetectionList list = detector.detect(scene.color, scene.segmentation);
    for (DetectionMethod m : rgbd::allMethods()) {
      const int b = rgbd::bestOf(list, m);
      ASSERT_GE(b, 0) << rgbd::methodName(m);
      const Detection& d = list.detections[b];
      const bool on_grid = at.x % 8 == 0 && at.y % 8 == 0;
      // Off the grid a sliding window is up to 4 px from the truth and sees a shifted image.
      const double min_score = m == DetectionMethod::kTargetScaling ? 0.99 : on_grid ? 0.95 : 0.7;
      std::cout << rgbd::methodName(m) << " at (" << at.x << "," << at.y << "): hog " << d.raw_score << " box "
                << d.box << "\n";
      EXPECT_GT(d.raw_score, min_score) << rgbd::methodName(m);
      EXPECT_LT(centreDistance(d, scene.truth), on_grid ? 1.0 : 8.0) << rgbd::methodName(m);
      if (m != DetectionMethod::kImageOnly) {
        EXPECT_EQ(d.segment_id, 2);
        EXPECT_FLOAT_EQ(d.weight, 1.0f);  // radius 0.15 m = the prior's mean
        EXPECT_FLOAT_EQ(d.centroid.x(), 0.2f);
      } else {
        EXPECT_EQ(d.segment_id, 0);
        EXPECT_TRUE(std::isnan(d.centroid.x()));
      }
      // Off the grid a slightly smaller scale can fit the shifted object better.
      if (on_grid) {
        EXPECT_FLOAT_EQ(d.template_scale, 1.0f) << rgbd::methodName(m);
      }
      EXPECT_FLOAT_EQ(d.score, d.raw_score * d.weight);
    }
    // The first method decides `best`.
    EXPECT_EQ(list.best, rgbd::bestOf(list, DetectionMethod::kMultiScale));
  }
}

TEST(Detector, MultiScaleFindsAShrunkenPrototype) {
  const rgbd::Prototype proto = syntheticPrototype();
  rgbd::Prototype small = proto;
  cv::resize(proto.image, small.image, {48, 64}, 0, 0, cv::INTER_AREA);  // scale 0.5
  PastedScene scene = pastedScene(small, {320, 96});
  rgbd::DetectorParams params = nativeSizeParams();
  params.methods = {DetectionMethod::kMultiScale, DetectionMethod::kSingleScale};
  rgbd::HogDetector detector(params);
  detector.setPrototypes({proto});
  const rgbd::DetectionList list = detector.detect(scene.color, scene.segmentation);
  const Detection& multi = list.detections[rgbd::bestOf(list, DetectionMethod::kMultiScale)];
  const Detection& single = list.detections[rgbd::bestOf(list, DetectionMethod::kSingleScale)];
  EXPECT_NEAR(multi.template_scale, 0.5f, 1e-6);
  EXPECT_GT(multi.raw_score, 0.85f);
  EXPECT_LT(centreDistance(multi, scene.truth), 6.0);
  EXPECT_GT(multi.raw_score, single.raw_score);  // scale 1 cannot match a half-size object
}

TEST(Detector, SegmentSmallerThanWindowGetsOneCentredWindow) {
  const rgbd::Prototype proto = syntheticPrototype();
  rgbd::DetectorParams params = nativeSizeParams();
  params.methods = {DetectionMethod::kSingleScale};
  rgbd::HogDetector detector(params);
  detector.setPrototypes({proto});
  const cv::Mat color = rgbd::detector_test::texturedImage({640, 480}, 5);
  rgbd::Segmentation seg;
  seg.segments = {segmentAt(1, {300, 200, 40, 40}), segmentAt(2, {0, 0, 20, 20}), segmentAt(3, {610, 450, 30, 30})};
  const rgbd::DetectionList list = detector.detect(color, seg);
  ASSERT_EQ(list.detections.size(), 3u);
  for (const Detection& d : list.detections) {
    EXPECT_EQ(d.box.size(), cv::Size(96, 128));
    EXPECT_TRUE((d.box & cv::Rect(0, 0, 640, 480)) == d.box) << "window inside the frame";
    if (d.segment_id == 1) {
      EXPECT_LE(centreDistance(d, {300, 200, 40, 40}), 6.0);
    } else if (d.segment_id == 2) {
      EXPECT_EQ(d.box.tl(), cv::Point(0, 0));  // clamped to the corner
    } else {
      EXPECT_EQ(d.box.br(), cv::Point(640, 480));
    }
  }
  // kSkip: a window that does not fit in the box is not scored; a box that fits it is
  // (one that fits only off the 8-pixel grid gets the centred window, up to 4 px over).
  rgbd::DetectorParams skip = params;
  skip.small_segment = rgbd::SmallSegment::kSkip;
  rgbd::HogDetector skipping(skip);
  skipping.setPrototypes({proto});
  seg.segments.push_back(segmentAt(4, {96, 96, 100, 130}));
  const rgbd::DetectionList sl = skipping.detect(color, seg);
  ASSERT_EQ(sl.detections.size(), 1u);
  EXPECT_EQ(sl.detections[0].segment_id, 4);
  EXPECT_TRUE((sl.detections[0].box & cv::Rect(96, 96, 100, 130)) == sl.detections[0].box);
  EXPECT_EQ(skipping.stats().windows_not_fitting, 3);
  seg.segments.pop_back();
  // Target scaling upsamples the small segment to the prototype instead.
  rgbd::DetectorParams ts = nativeSizeParams();
  ts.methods = {DetectionMethod::kTargetScaling};
  rgbd::HogDetector target(ts);
  target.setPrototypes({proto});
  const rgbd::DetectionList tl = target.detect(color, seg);
  ASSERT_EQ(tl.detections.size(), 3u);
  for (const Detection& d : tl.detections) EXPECT_LE(d.box.width, 40);
}

TEST(Detector, WindowLargerThanFrameIsSkippedAndCounted) {
  rgbd::HogDetector detector(nativeSizeParams());
  detector.setPrototypes({syntheticPrototype()});
  const cv::Mat color = rgbd::detector_test::texturedImage({80, 80}, 5);  // smaller than 96x128 at scales >= 0.7
  rgbd::Segmentation seg;
  seg.segments = {segmentAt(1, {10, 10, 50, 50})};
  const rgbd::DetectionList list = detector.detect(color, seg);
  EXPECT_GT(detector.stats().windows_too_large, 0);
  for (const Detection& d : list.detections) {
    EXPECT_LE(d.box.width, 80);
    EXPECT_LE(d.box.height, 80);
    EXPECT_NE(d.method, DetectionMethod::kSingleScale);  // scale 1 never fits
  }
  EXPECT_GE(rgbd::bestOf(list, DetectionMethod::kMultiScale), 0);
  EXPECT_GE(rgbd::bestOf(list, DetectionMethod::kTargetScaling), 0);
}

TEST(Detector, SegmentsOutsideTheImageAreSkippedAndCounted) {
  rgbd::HogDetector detector(nativeSizeParams());
  detector.setPrototypes({syntheticPrototype()});
  const cv::Mat color = rgbd::detector_test::texturedImage({320, 240}, 6);
  rgbd::Segmentation seg;
  seg.segments = {segmentAt(1, {400, 300, 50, 50}), segmentAt(2, {-100, -100, 50, 50}), segmentAt(3, {-20, 100, 60, 3}),
                  segmentAt(4, {300, 200, 100, 100})};  // 4: partly outside, clipped
  const rgbd::DetectionList list = detector.detect(color, seg);
  EXPECT_EQ(detector.stats().segments_outside, 2 * 3);  // per segment method
  EXPECT_EQ(detector.stats().segments_too_small, 3);
  for (const Detection& d : list.detections) {
    if (d.method != DetectionMethod::kImageOnly) {
      EXPECT_EQ(d.segment_id, 4);
    }
  }
}

TEST(Detector, SizePriorWeights) {
  EXPECT_FLOAT_EQ(rgbd::sizePriorWeight(0.15, 0.15, 0.10), 1.0f);
  EXPECT_NEAR(rgbd::sizePriorWeight(0.25, 0.15, 0.10), std::exp(-0.5), 1e-6);
  EXPECT_NEAR(rgbd::sizePriorWeight(0.05, 0.15, 0.10), std::exp(-0.5), 1e-6);
  EXPECT_NEAR(rgbd::sizePriorWeight(0.35, 0.15, 0.10), std::exp(-2.0), 1e-6);
  EXPECT_NEAR(rgbd::sizePriorWeight(1.15, 0.15, 0.10), std::exp(-50.0), 1e-20);

  const rgbd::Prototype proto = syntheticPrototype();
  PastedScene scene = pastedScene(proto, {200, 160});
  scene.segmentation.segments[1].radius = 0.35f;
  rgbd::DetectorParams params = nativeSizeParams();
  params.methods = {DetectionMethod::kSingleScale};
  rgbd::HogDetector with(params);
  with.setPrototypes({proto});
  const rgbd::DetectionList a = with.detect(scene.color, scene.segmentation);
  params.size_prior = false;
  rgbd::HogDetector without(params);
  without.setPrototypes({proto});
  const rgbd::DetectionList b = without.detect(scene.color, scene.segmentation);
  auto ofSegment = [](const rgbd::DetectionList& l, int id) {
    for (const Detection& d : l.detections)
      if (d.segment_id == id) return d;
    return Detection{};
  };
  const Detection wa = ofSegment(a, 2), wb = ofSegment(b, 2);
  EXPECT_NEAR(wa.weight, std::exp(-2.0), 1e-6);
  EXPECT_NEAR(wa.score, wa.raw_score * std::exp(-2.0), 1e-6);
  EXPECT_FLOAT_EQ(wb.weight, 1.0f);
  EXPECT_FLOAT_EQ(wa.raw_score, wb.raw_score);
}

TEST(Detector, DeterministicAcrossCallsAndInstances) {
  const rgbd::Prototype proto = syntheticPrototype();
  const PastedScene scene = pastedScene(proto, {96, 64});
  rgbd::HogDetector a(nativeSizeParams()), b(nativeSizeParams());
  a.setPrototypes({proto});
  b.setPrototypes({proto});
  const rgbd::DetectionList x = a.detect(scene.color, scene.segmentation);
  const rgbd::DetectionList y = a.detect(scene.color, scene.segmentation);
  const rgbd::DetectionList z = b.detect(scene.color, scene.segmentation);
  ASSERT_EQ(x.detections.size(), y.detections.size());
  ASSERT_EQ(x.detections.size(), z.detections.size());
  for (size_t i = 0; i < x.detections.size(); ++i) {
    EXPECT_EQ(x.detections[i].score, y.detections[i].score);
    EXPECT_EQ(x.detections[i].score, z.detections[i].score);
    EXPECT_EQ(x.detections[i].box, z.detections[i].box);
  }
  EXPECT_EQ(x.best, z.best);
}

TEST(Detector, NonMaximumSuppression) {
  auto det = [](float score, cv::Rect box) {
    Detection d;
    d.score = score;
    d.box = box;
    return d;
  };
  const std::vector<Detection> kept = rgbd::nonMaximumSuppression(
      {det(0.5f, {0, 0, 10, 10}), det(0.9f, {1, 1, 10, 10}), det(0.7f, {50, 50, 10, 10}), det(0.6f, {52, 50, 10, 10})},
      0.5, 10);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_FLOAT_EQ(kept[1].score, 0.7f);
  EXPECT_EQ(rgbd::nonMaximumSuppression({det(0.5f, {0, 0, 1, 1}), det(0.4f, {5, 5, 1, 1})}, 0.5, 1).size(), 1u);
}

TEST(Detector, MethodNames) {
  for (DetectionMethod m : rgbd::allMethods()) EXPECT_EQ(rgbd::parseMethod(rgbd::methodName(m)), m);
  EXPECT_THROW(rgbd::parseMethod("sliding"), std::invalid_argument);
}

TEST(Detector, BadParametersThrow) {
  rgbd::DetectorParams p;
  p.methods.clear();
  EXPECT_THROW(rgbd::HogDetector{p}, std::invalid_argument);
  p = {};
  p.min_scale = 0;
  EXPECT_THROW(rgbd::HogDetector{p}, std::invalid_argument);
  p = {};
  p.size_prior_sd_m = 0;
  EXPECT_THROW(rgbd::HogDetector{p}, std::invalid_argument);
  rgbd::HogDetector d;
  EXPECT_THROW(d.detect(cv::Mat(100, 100, CV_8UC3), rgbd::Segmentation{}), std::logic_error);  // no prototypes
}

TEST(Prototypes, BadPrototypesGiveClearErrors) {
  rgbd::test::TempDir tmp;
  auto message = [](const std::string& path) {
    try {
      rgbd::loadPrototype(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(tmp.str() + "/missing.png").find("does not exist"), std::string::npos);
  { std::ofstream(tmp.str() + "/garbage.png") << "not an image"; }
  EXPECT_NE(message(tmp.str() + "/garbage.png").find("not a readable image"), std::string::npos);
  cv::imwrite(tmp.str() + "/tiny.png", cv::Mat(10, 40, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_NE(message(tmp.str() + "/tiny.png").find("smaller than one 16x16 HOG block"), std::string::npos);
  EXPECT_NE(message(tmp.str()).find("not a file"), std::string::npos);

  // A flat image loads but has no gradients: the detector refuses it by name.
  cv::imwrite(tmp.str() + "/flat.png", cv::Mat(64, 64, CV_8UC3, cv::Scalar(9, 9, 9)));
  rgbd::HogDetector d;
  try {
    d.setPrototypes({rgbd::loadPrototype(tmp.str() + "/flat.png")});
    ADD_FAILURE() << "flat prototype accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("flat.png"), std::string::npos);
  }
  EXPECT_THROW(d.setPrototypes(std::vector<rgbd::Prototype>{}), std::runtime_error);

  // A PNG with alpha: alpha is the mask.
  cv::Mat bgra(64, 48, CV_8UC4, cv::Scalar(10, 200, 30, 0));
  bgra(cv::Rect(8, 8, 32, 48)).setTo(cv::Scalar(10, 200, 30, 255));
  cv::imwrite(tmp.str() + "/masked.png", bgra);
  const rgbd::Prototype masked = rgbd::loadPrototype(tmp.str() + "/masked.png");
  ASSERT_FALSE(masked.mask.empty());
  EXPECT_EQ(cv::countNonZero(masked.mask), 32 * 48);

  // No --prototype: the default one the build renders, and a clear error when it is absent.
  rgbd::DetectorOptions none;
  setenv("RGBD_DEFAULT_PROTOTYPE", (tmp.str() + "/masked.png").c_str(), 1);
  EXPECT_EQ(none.loadPrototypes().size(), 1u);
  setenv("RGBD_DEFAULT_PROTOTYPE", (tmp.str() + "/absent.png").c_str(), 1);
  try {
    none.loadPrototypes();
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--prototype"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("absent.png"), std::string::npos);
  }
  unsetenv("RGBD_DEFAULT_PROTOTYPE");
}

TEST(Prototypes, NodeWithAReportMethodRefusesToStartWithoutAPrototype) {
  // The node's default (whitened-hog alone) needs no prototype; a report method does.
  const auto r = rgbd::test::runShell("RGBD_DEFAULT_PROTOTYPE=/nonexistent.png " + rgbd::test::binDir() +
                                      "/hog-detector --methods whitened-hog,multi-scale --lcm-url memq:// 2>&1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--prototype"), std::string::npos) << r.output;
  const auto bad = rgbd::test::runShell(rgbd::test::binDir() +
                                           "/hog-detector --lcm-url memq:// --prototype /nonexistent.png 2>&1");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("/nonexistent.png"), std::string::npos) << bad.output;
  const auto help = rgbd::test::runShell(rgbd::test::binDir() + "/hog-detector --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--methods"), std::string::npos);
}

}  // namespace

// The training library's pieces on data where the answer is known by hand.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/training/combiner_fit.hpp"
#include "rgbd/training/sources.hpp"
#include "rgbd/training/trainer.hpp"
#include "test_images.hpp"
#include "test_support.hpp"

namespace {

namespace t = rgbd::training;

t::SegmentSample sample(int frame, double hog, bool on_bag) {
  t::SegmentSample s;
  s.frame = frame;
  s.hog = hog;
  s.window_in_label = on_bag;
  s.positive = on_bag;
  s.negative = !on_bag;
  return s;
}

// Three labelled frames whose best segments score 5 (on the bag), 4 (on the bag), 3 (off the bag),
// and a bag-less frame whose best scores 3.5: the best threshold keeps 5 and 4 and nothing else.
TEST(Training, ThresholdKeepsTheFramesThatPay) {
  const std::vector<t::SegmentSample> samples = {sample(0, 5, true), sample(0, 1, false), sample(1, 4, true),
                                                 sample(2, 3, false), sample(3, 3.5, false)};
  const std::vector<t::FrameInfo> frames = {{true, false}, {true, false}, {true, false}, {false, false}};
  rgbd::whitened::Combiner c;
  c.terms = rgbd::whitened::kHogTerm;
  c.weights = {1, 0, 0};
  const t::ThresholdChoice best = t::chooseThreshold(c, samples, frames, t::ThresholdObjective{});
  EXPECT_EQ(best.correct, 2);
  EXPECT_EQ(best.fp, 0);
  // Halfway between 4 and the next lower best (3.5), in logits.
  EXPECT_NEAR(rgbd::whitened::logitOf(best.threshold), 3.75, 1e-9);
  // A real bag-less frame weighted 3: still the same choice; weighted, a threshold under 3.5
  // would cost 3 instead of 1.
  t::ThresholdObjective weighted;
  weighted.real_weight = 3;
  const std::vector<t::FrameInfo> real = {{true, false}, {true, false}, {true, false}, {false, true}};
  EXPECT_EQ(t::chooseThreshold(c, samples, real, weighted).correct, 2);
}

// With max_fp_rate 1 (one false positive per bag-less frame allowed) every frame is kept.
TEST(Training, ThresholdWithinAFalsePositiveRate) {
  const std::vector<t::SegmentSample> samples = {sample(0, 5, true), sample(1, 2, true), sample(2, 3, false)};
  const std::vector<t::FrameInfo> frames = {{true, false}, {true, false}, {false, false}};
  rgbd::whitened::Combiner c;
  c.weights = {1, 0, 0};
  t::ThresholdObjective o;
  o.max_fp_rate = 1.0;
  const t::ThresholdChoice all = t::chooseThreshold(c, samples, frames, o);
  EXPECT_EQ(all.correct, 2);
  EXPECT_EQ(all.fp_bagless, 1);
  o.max_fp_rate = 0.0;
  const t::ThresholdChoice none = t::chooseThreshold(c, samples, frames, o);
  EXPECT_EQ(none.correct, 1);
  EXPECT_EQ(none.fp_bagless, 0);
}

// generated_fp_cap: only the real frames count, among thresholds that keep the generated bag-less
// frames within the cap. Real bags at 5 and 3, a real bag-less frame at 2, a generated bag-less
// frame at 4: with cap 0 the threshold stays above 4 (one bag found); with cap 1 the generated
// false positive is allowed and the threshold goes down to 2.5 (both bags, no real false positive).
TEST(Training, GeneratedFalsePositiveCap) {
  const std::vector<t::SegmentSample> samples = {sample(0, 5, true), sample(1, 2, false), sample(2, 4, false),
                                                 sample(3, 3, true)};
  const std::vector<t::FrameInfo> frames = {{true, true}, {false, true}, {false, false}, {true, true}};
  rgbd::whitened::Combiner c;
  c.weights = {1, 0, 0};
  t::ThresholdObjective o;
  o.generated_fp_cap = 0;
  const t::ThresholdChoice strict = t::chooseThreshold(c, samples, frames, o);
  EXPECT_EQ(strict.correct, 1);
  EXPECT_EQ(strict.fp_bagless, 0);
  o.generated_fp_cap = 1;
  const t::ThresholdChoice loose = t::chooseThreshold(c, samples, frames, o);
  EXPECT_EQ(loose.correct, 2);     // the real bag at 3 too
  EXPECT_EQ(loose.fp_bagless, 1);  // the generated frame at 4, allowed by the cap
  EXPECT_NEAR(rgbd::whitened::logitOf(loose.threshold), 2.5, 1e-9);
}

TEST(Training, LogisticSeparatesOneFeature) {
  Eigen::MatrixXd x(6, 1);
  Eigen::VectorXd y(6);
  x << -3, -2, -1, 1, 2, 3;
  y << 0, 0, 0, 1, 1, 1;
  Eigen::VectorXd beta;
  t::fitLogistic(x, y, beta);
  EXPECT_NEAR(beta[0], 0.0, 1e-6);  // symmetric data: no bias
  EXPECT_GT(beta[1], 1.0);
}

// Held-out predictions come from forests that did not see the scene. Each of 10 scenes has its
// own value of every shape input, and its segments are all bags or all other segments (by the
// scene's parity), so only memorising a scene can tell them apart: the forest grown on
// everything does (in-sample), the held-out predictions cannot.
TEST(Training, ForestHeldOutPredictionsDoNotSeeTheScene) {
  std::vector<t::SegmentSample> samples;
  std::vector<t::FrameInfo> frames;
  for (int scene = 0; scene < 10; ++scene)
    for (int k = 0; k < 8; ++k) {
      const int frame = static_cast<int>(frames.size());
      frames.push_back({true, true, scene});
      t::SegmentSample s = sample(frame, 1.0, scene % 2 == 0);
      s.shape_features = {0.1 * scene, 0.2 * scene, 0.3 * scene, 0.05 * scene};
      s.segment.shape = s.shape_features;
      s.segment.depth_m = 1.0 + scene;
      s.segment.radius_m = 0.1 + 0.01 * scene;
      s.segment.points = 100 + 10 * scene;
      s.segment.aspect = (10.0 + scene) / 20.0;
      samples.push_back(s);
    }
  t::ForestFitOptions o;
  o.forest.min_leaf = 2;
  const t::ForestFit fit = t::fitForest(rgbd::whitened::kShapeTerm, samples, frames, o);
  double in_sample_error = 0, held_out_error = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const double y = samples[i].positive ? 1.0 : 0.0;
    const double p = fit.forest.predict(rgbd::whitened::forestInput(rgbd::whitened::kShapeTerm, t::describeSample(samples[i])));
    const double q = 1.0 / (1.0 + std::exp(-fit.held_out[i]));
    in_sample_error += std::abs(p - y) / samples.size();
    held_out_error += std::abs(q - y) / samples.size();
  }
  EXPECT_LT(in_sample_error, 0.2);
  EXPECT_GT(held_out_error, 0.4);
  // Fewer scenes than folds cannot be held out.
  const std::vector<t::FrameInfo> one_scene(frames.size(), t::FrameInfo{true, true, 0});
  EXPECT_THROW(t::fitForest(rgbd::whitened::kShapeTerm, samples, one_scene, o), std::invalid_argument);
}

TEST(Training, ColourLogRatioIsLaplaceSmoothed) {
  // Bag pixels all in bin 0, other pixels all in bin 1, 2 bins: (3/4) / (1/4) = 3 in bin 0.
  const std::vector<double> llr = t::colourLogRatio({2, 0}, {0, 2});
  ASSERT_EQ(llr.size(), 2u);
  EXPECT_NEAR(llr[0], std::log(3.0), 1e-12);
  EXPECT_NEAR(llr[1], -std::log(3.0), 1e-12);
}

TEST(Training, PhotoBoxListsAndTheirErrors) {
  rgbd::test::TempDir dir;
  std::ofstream(dir.str() + "/instances.csv") << "image,mask,x_min,y_min,x_max,y_max,mask_pixels\n"
                                              << "images/a.jpg,masks/a.png,10,20,40,80,5\n"
                                              << "images/b.jpg,masks/b.png,1,2,3,4,5\n";
  const auto a = t::readInstanceBoxes(dir.str() + "/instances.csv", [](const std::string& n) { return n == "a.jpg"; });
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].box, cv::Rect(10, 20, 30, 60));
  EXPECT_EQ(a[0].image, dir.str() + "/images/a.jpg");
  EXPECT_EQ(a[0].mask, dir.str() + "/masks/a.png");
  std::ofstream(dir.str() + "/boxes.csv") << "image,x_min,y_min,x_max,y_max\nimages/n_3.JPEG,0,0,31,31\n";
  const auto b = t::readPhotoBoxes(dir.str() + "/boxes.csv", [](const std::string&) { return true; });
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].box, cv::Rect(0, 0, 32, 32));  // max corner inclusive in boxes.csv
  std::ofstream(dir.str() + "/bad.csv") << "image,x_min,y_min,x_max,y_max\nimages/n_3.JPEG,0,zero,31,31\n";
  try {
    t::readPhotoBoxes(dir.str() + "/bad.csv", [](const std::string&) { return true; });
    FAIL() << "a malformed row was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv"), std::string::npos) << e.what();
  }
  EXPECT_THROW(t::readPhotoBoxes(dir.str() + "/missing.csv", [](const std::string&) { return true; }),
               std::runtime_error);
}

TEST(Training, TrainSideLeavesUnseenAndExcludedPhotosOut) {
  rgbd::test::TempDir dir;
  std::filesystem::create_directories(dir.str() + "/config");
  std::filesystem::create_directories(dir.str() + "/data/bp");
  std::ofstream(dir.str() + "/config/split.yaml")
      << "data_dir: data\n"
      << "backpacks: {instances: bp/instances.csv, unseen_photos: [u1], excluded_photos: [x1]}\n"
      << "tiny: {boxes: bp/boxes.csv, unseen_modulus: 5}\n"
      << "backgrounds: {train: [], unseen: []}\n";
  std::ofstream(dir.str() + "/data/bp/instances.csv") << "image,mask,x_min,y_min,x_max,y_max\n"
                                                      << "images/u1.jpg,masks/u1.png,0,0,20,20\n"
                                                      << "images/x1.jpg,masks/x1.png,0,0,20,20\n"
                                                      << "images/t1.jpg,masks/t1.png,0,0,20,20\n";
  std::ofstream(dir.str() + "/data/bp/boxes.csv") << "image,x_min,y_min,x_max,y_max\n"
                                                  << "images/n_0.JPEG,0,0,31,31\nimages/n_7.JPEG,0,0,31,31\n"
                                                  << "images/n_10.JPEG,0,0,31,31\n";
  const std::string yaml = dir.str() + "/config/split.yaml";
  const auto train = t::trainInstances(yaml);
  ASSERT_EQ(train.size(), 1u);
  EXPECT_EQ(std::filesystem::path(train[0].image).filename(), "t1.jpg");
  const auto tiny = t::trainTinyPhotos(yaml);
  ASSERT_EQ(tiny.size(), 1u);  // n_0 and n_10 are unseen
  EXPECT_EQ(std::filesystem::path(tiny[0].image).filename(), "n_7.JPEG");
  EXPECT_THROW(t::trainInstances(dir.str() + "/config/missing.yaml"), std::runtime_error);
}

// The real backpack photos of the shared data as positives: all 17 boxes are at least 16 px,
// so each gives a window and its mirror image; every mask pixel counts as bag colour.
TEST(Training, RealPhotosArePositivesAndColour) {
  const std::string csv = rgbd::test::sharedDataDir() + "/backpacks/instances.csv";
  if (!std::filesystem::exists(csv)) GTEST_SKIP() << "no " << csv << " (the shared real data is absent)";
  t::TrainerOptions o;
  o.clusters = 0;
  o.real_clusters = 2;
  t::Trainer trainer(o);
  const auto photos = t::readInstanceBoxes(csv, [](const std::string&) { return true; });
  ASSERT_EQ(photos.size(), 17u);
  EXPECT_EQ(t::addPhotoPositives(trainer, photos), 17);
  int64_t mask_pixels = 0;
  for (const auto& p : photos) mask_pixels += cv::countNonZero(cv::imread(p.mask, cv::IMREAD_GRAYSCALE));
  EXPECT_EQ(trainer.counts().photo_colour_pixels, mask_pixels);
  for (size_t i = 0; i < 2; ++i) trainer.addBackground(cv::imread(photos[i].image));  // ~1 s each
  trainer.buildTemplates();
  EXPECT_EQ(trainer.counts().real_positives, 34);
  EXPECT_EQ(trainer.counts().generated_positives, 0);
}

rgbd::Segment segmentAt(int id, cv::Rect box) {
  rgbd::Segment s;
  s.id = id;
  s.bbox = box;
  s.num_points = box.area();
  return s;
}

cv::Mat withNoise(cv::Mat img, unsigned seed) {
  cv::Mat noise(img.size(), CV_8UC3);
  cv::theRNG().state = seed;
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(8));
  cv::add(img, noise, img);
  return img;
}

// The logistic HOG term learns one object (a fixed texture, pasted at several sizes with fresh noise)
// against the clutter segments of other frames (other textures). On new pastes and new clutter it
// ranks every paste above every clutter segment, and the clutter it learned against has z mean 0, sd 1.
TEST(Training, LogisticTemplateTellsTheObjectFromClutter) {
  namespace dt = rgbd::detector_test;
  t::TrainerOptions o;
  o.hog_term = "logistic";
  o.clusters = o.real_clusters = 0;
  o.margin_cells = 0;
  o.box_scales = {1.0};
  t::Trainer trainer(o);
  const cv::Mat object = dt::texturedImage({72, 96}, 11);
  auto scene = [&](unsigned seed, const cv::Rect& at, const cv::Rect& clutter) {
    cv::Mat img = dt::smoothBackground({320, 240});
    cv::Mat pasted;
    cv::resize(object, pasted, at.size(), 0, 0, cv::INTER_AREA);
    pasted.copyTo(img(at));
    dt::texturedImage(clutter.size(), 100 + seed).copyTo(img(clutter));
    return withNoise(img, seed);
  };
  std::vector<cv::Rect> train_clutter;
  rgbd::Segmentation seg;
  for (unsigned i = 0; i < 24; ++i) {
    const cv::Rect at(20 + 4 * (i % 5), 30, 48 + 4 * (i % 6), 64 + 4 * (i % 6));
    const cv::Rect clutter(170 + 3 * (i % 4), 40 + 5 * (i % 3), 60 + 4 * (i % 5), 80);
    const cv::Mat img = scene(i, at, clutter);
    trainer.addBackground(img);
    trainer.addPositives(img, {at}, true, true);
    seg.segments = {segmentAt(1, at), segmentAt(2, clutter)};
    trainer.addNegatives(img, seg, {at});  // the object's own segment is not a negative
    train_clutter.push_back(clutter);
  }
  EXPECT_EQ(trainer.negatives(), 24);
  trainer.buildTemplates();
  ASSERT_EQ(trainer.model().templates.size(), 1u);
  EXPECT_EQ(trainer.model().templates[0].name.rfind("logistic: 48 positive and 24 negative windows", 0), 0u)
      << trainer.model().templates[0].name;
  const rgbd::whitened::Scorer scorer(trainer.model(), rgbd::whitened::kHogTerm);
  double sum = 0, sum2 = 0;
  for (unsigned i = 0; i < 24; ++i) {
    const cv::Mat img = scene(i, cv::Rect(20 + 4 * (i % 5), 30, 48 + 4 * (i % 6), 64 + 4 * (i % 6)), train_clutter[i]);
    const double z = scorer.hogTerm(img, train_clutter[i]).hog;
    sum += z, sum2 += z * z;
  }
  // (within the rounding of the scorer's float dot products: w.x is ~100 sd of the clutter from 0)
  EXPECT_NEAR(sum / 24, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / 24 - (sum / 24) * (sum / 24)), 1.0, 0.02);
  double lowest_object = 1e9, highest_clutter = -1e9;
  for (unsigned i = 50; i < 62; ++i) {
    const cv::Rect at(30 + 2 * (i % 7), 40, 52 + 5 * (i % 5), 70 + 5 * (i % 5)), clutter(180, 50, 70, 90);
    const cv::Mat img = scene(i, at, clutter);
    lowest_object = std::min(lowest_object, static_cast<double>(scorer.hogTerm(img, at).hog));
    highest_clutter = std::max(highest_clutter, static_cast<double>(scorer.hogTerm(img, clutter).hog));
  }
  EXPECT_GT(lowest_object, highest_clutter);
  EXPECT_GT(lowest_object, 3.0);  // several sd of the clutter above its mean
}

TEST(Training, LogisticTemplateNeedsNegatives) {
  t::TrainerOptions o;
  o.hog_term = "logistic";
  o.clusters = o.real_clusters = 0;
  t::Trainer trainer(o);
  const cv::Mat img = rgbd::detector_test::texturedImage({320, 240}, 3);
  trainer.addBackground(img);
  trainer.addPositives(img, {cv::Rect(10, 10, 64, 64)}, true);
  try {
    trainer.buildTemplates();
    FAIL() << "no negatives, no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("1 positive and 0 negative windows"), std::string::npos) << e.what();
  }
  o.hog_term = "svm";
  EXPECT_THROW(t::Trainer{o}, std::invalid_argument);
}

// Cross-fitting by photo: two objects (two textures, "photos" a and b) give the real positives, each
// photo its own fold. A calibration frame of a's object, tagged a, is scored by the real cluster built
// from b's positives alone: exactly what a trainer that never saw a gives it, and lower than the
// model's own templates (which learned a) give the same frame untagged.
TEST(Training, CrossFittingScoresAPhotoWithoutItsPositives) {
  namespace dt = rgbd::detector_test;
  const cv::Mat object_a = dt::texturedImage({72, 96}, 11), object_b = dt::texturedImage({72, 96}, 12);
  auto scene = [&](const cv::Mat& object, unsigned seed, const cv::Rect& at) {
    cv::Mat img = dt::smoothBackground({320, 240});
    cv::Mat pasted;
    cv::resize(object, pasted, at.size(), 0, 0, cv::INTER_AREA);
    pasted.copyTo(img(at));
    return withNoise(img, seed);
  };
  auto options = [](int folds) {
    t::TrainerOptions o;
    o.clusters = 0;
    o.real_clusters = 1;
    o.margin_cells = 0;
    o.box_scales = {1.0};
    o.photo_folds = folds;
    return o;
  };
  t::Trainer crossfit(options(2)), without_a(options(0));
  for (unsigned i = 0; i < 8; ++i) {
    const cv::Rect at(20 + 6 * i, 30, 56 + 4 * (i % 3), 72 + 4 * (i % 3));
    const cv::Mat bg = withNoise(dt::smoothBackground({320, 240}), 200 + i);
    crossfit.addBackground(bg), without_a.addBackground(bg);
    crossfit.addPositives(scene(object_a, i, at), {at}, true, true, "a");
    const cv::Mat b = scene(object_b, 100 + i, at);
    crossfit.addPositives(b, {at}, true, true, "b");
    without_a.addPositives(b, {at}, true, true, "b");
  }
  crossfit.buildTemplates();
  without_a.buildTemplates();
  EXPECT_EQ(crossfit.photoFolds(), (std::map<std::string, int>{{"a", 0}, {"b", 1}}));
  const cv::Rect at(90, 60, 64, 80);
  const cv::Mat frame = scene(object_a, 50, at);
  rgbd::Segmentation seg;
  seg.segments = {segmentAt(1, at)};
  crossfit.addCalibrationFrame(frame, seg, {at}, true, "s", "a");
  crossfit.addCalibrationFrame(frame, seg, {at}, true, "s");
  without_a.addCalibrationFrame(frame, seg, {at}, true, "s");
  ASSERT_EQ(crossfit.samples().size(), 2u);
  ASSERT_EQ(without_a.samples().size(), 1u);
  EXPECT_EQ(crossfit.counts().calib_cross_fitted, 1);
  EXPECT_NEAR(crossfit.samples()[0].hog, without_a.samples()[0].hog, 1e-9);
  EXPECT_LT(crossfit.samples()[0].hog, crossfit.samples()[1].hog - 1.0)
      << "a's own positives should lift its z by more than 1";
}

// The shape and colour terms cross-fitted by photo: a large red object (photo a) and a small blue one
// (photo b), each with grey clutter of about a's size. A frame of a's object takes the shape ratios of b's bag
// segments and the colour ratio of b's bag pixels, against all other segments (computed here by
// hand from the frames' segments and histograms); the model keeps the ratios of all.
TEST(Training, CrossFittingLeavesAPhotosShapeAndColourOutOfItsFrames) {
  namespace dt = rgbd::detector_test;
  auto tinted = [](unsigned seed, const cv::Scalar& tint) {
    cv::Mat m = dt::texturedImage({72, 96}, seed) * 0.4;
    return cv::Mat(m + tint);
  };
  const cv::Mat object_a = tinted(11, {140, 20, 20}), object_b = tinted(12, {20, 20, 140});
  const cv::Mat clutter = tinted(13, {70, 70, 70});
  const cv::Rect at(30, 40, 72, 96), other(180, 60, 72, 96);
  auto frame = [&](const cv::Mat& object, unsigned seed) {
    cv::Mat img = dt::smoothBackground({320, 240});
    object.copyTo(img(at));
    clutter.copyTo(img(other));
    return withNoise(img, seed);
  };
  // Per frame: the object's extent (a: ~0.5 m, b: ~0.3 m) and the clutter's (~0.45 m: without a's
  // bags, a's look more like it than like b's).
  auto segmentation = [&](unsigned i) {
    rgbd::Segmentation seg;
    seg.segments = {segmentAt(1, at), segmentAt(2, other)};
    const float e = 0.01f * static_cast<float>(i);
    seg.segments[0].extent = i % 2 ? Eigen::Vector3f(0.3f + e, 0.2f, 0.1f) : Eigen::Vector3f(0.5f + e, 0.35f, 0.2f);
    seg.segments[1].extent = Eigen::Vector3f(0.45f + e, 0.3f, 0.16f);
    seg.labels = cv::Mat::zeros(240, 320, CV_16UC1);
    seg.labels(at).setTo(1);
    seg.labels(other).setTo(2);
    return seg;
  };
  t::TrainerOptions o;
  o.clusters = 0;
  o.real_clusters = 1;
  o.margin_cells = 0;
  o.box_scales = {1.0};
  o.photo_folds = 2;
  t::Trainer trainer(o);
  trainer.addBackground(withNoise(dt::smoothBackground({320, 240}), 7));
  trainer.addPositives(frame(object_a, 1), {at}, true, false, "a");
  trainer.addPositives(frame(object_b, 2), {at}, true, false, "b");
  trainer.buildTemplates();
  std::vector<cv::Mat> frames;
  for (unsigned i = 0; i < 12; ++i) {
    frames.push_back(frame(i % 2 ? object_b : object_a, 20 + i));
    trainer.addCalibrationFrame(frames.back(), segmentation(i), {at}, true, "scene" + std::to_string(i),
                                i % 2 ? "b" : "a");
  }
  trainer.finish({});
  namespace w = rgbd::whitened;
  std::vector<double> bag_b(w::kColourBins, 0.0), bag_all = bag_b, others = bag_b;
  std::array<std::vector<double>, 4> shape_b, shape_all, shape_others;
  for (unsigned i = 0; i < 12; ++i) {
    const rgbd::Segmentation seg = segmentation(i);
    const auto h = w::Scorer::colourHistograms(frames[i], seg);
    for (int b = 0; b < w::kColourBins; ++b) {
      bag_all[b] += h[0][b], others[b] += h[1][b];
      if (i % 2) bag_b[b] += h[0][b];
    }
    const auto bag = w::shapeFeatures(seg.segments[0]), clutter = w::shapeFeatures(seg.segments[1]);
    for (int k = 0; k < 4; ++k) {
      shape_all[k].push_back(bag[k]), shape_others[k].push_back(clutter[k]);
      if (i % 2) shape_b[k].push_back(bag[k]);
    }
  }
  // Shape: frame 0's bag under b's ratios, and under the model's (all bags').
  const auto f0 = w::shapeFeatures(segmentation(0).segments[0]);
  double shape_without_a = 0, shape_with_all = 0;
  for (int k = 0; k < 4; ++k) {
    const std::string name = w::kShapeFeatureNames[k];
    EXPECT_EQ(trainer.model().shape[k](f0[k]), t::fitRatio(name, shape_all[k], shape_others[k])(f0[k])) << name;
    shape_without_a += t::fitRatio(name, shape_b[k], shape_others[k])(f0[k]);
    shape_with_all += trainer.model().shape[k](f0[k]);
  }
  EXPECT_EQ(trainer.model().colour_llr, t::colourLogRatio(bag_all, others));
  const std::vector<double> llr_without_a = t::colourLogRatio(bag_b, others);
  const auto h0 = w::Scorer::colourHistograms(frames[0], segmentation(0))[0];
  double with_b = 0, with_all = 0;
  int n = 0;
  for (int b = 0; b < rgbd::whitened::kColourBins; ++b)
    with_b += h0[b] * llr_without_a[b], with_all += h0[b] * trainer.model().colour_llr[b], n += h0[b];
  const t::SegmentSample& a_bag = trainer.samples()[0];
  ASSERT_TRUE(a_bag.positive);
  EXPECT_NEAR(a_bag.shape, shape_without_a, 1e-9);
  EXPECT_LT(a_bag.shape, shape_with_all - 1.0) << "a's own segments should lift its shape term";
  EXPECT_NEAR(a_bag.colour, with_b / n, 1e-9);
  EXPECT_LT(a_bag.colour, with_all / n - 1.0) << "a's own pixels should lift its colour term";
}

TEST(Training, CrossFittingNeedsEnoughPhotosAndRealClusters) {
  t::TrainerOptions o;
  o.clusters = 0;
  o.real_clusters = 1;
  o.photo_folds = 21;
  EXPECT_THROW(t::Trainer{o}, std::invalid_argument);
  o.photo_folds = 2;
  o.hog_term = "logistic";
  EXPECT_THROW(t::Trainer{o}, std::invalid_argument);
  o.hog_term = "lda";
  o.real_clusters = 0;
  EXPECT_THROW(t::Trainer{o}, std::invalid_argument);
  o.real_clusters = 1;
  t::Trainer trainer(o);
  const cv::Mat img = rgbd::detector_test::texturedImage({320, 240}, 3);
  trainer.addBackground(img);
  trainer.addPositives(img, {cv::Rect(10, 10, 64, 64)}, true, false, "only-photo");
  try {
    trainer.buildTemplates();
    FAIL() << "2 folds of 1 photo, no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("1 known photos"), std::string::npos) << e.what();
  }
}

// composites.csv names the instance of each frame; the photo is the instance without its annotation id.
TEST(Training, CompositePhotosNameEachFramesPhoto) {
  rgbd::test::TempDir dir;
  EXPECT_EQ(t::compositePhotos(dir.str(), 2), (std::vector<std::string>{"", ""}));  // no composites.csv
  std::ofstream(dir.str() + "/composites.csv")
      << "timestamp,background_frame,instance,pose\n"
      << "1.000000,0,cocotiny_000000188417_1171672,standing\n"
      << "1.033333,1,cocomini_000000192699_1823855,lying\n"
      << "1.066667,0,-,none\n";
  EXPECT_EQ(t::compositePhotos(dir.str(), 3),
            (std::vector<std::string>{"cocotiny_000000188417", "cocomini_000000192699", ""}));
  try {
    t::compositePhotos(dir.str(), 4);
    FAIL() << "3 rows for 4 frames, no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("composites.csv': 3 rows for 4 frames"), std::string::npos) << e.what();
  }
}

}  // namespace

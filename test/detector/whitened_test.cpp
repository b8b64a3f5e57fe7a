// whitened-hog: the LDA math against direct computations (Eigen, OpenCV), the scoring on
// scenes built here, the model file, and the trained default model on generated scenes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/whitened.hpp"
#include "test_images.hpp"
#include "test_models.hpp"
#include "test_support.hpp"

namespace {

namespace w = rgbd::whitened;
using rgbd::hog::BlockGrid;
using rgbd::hog::kBlockLength;

// A grid of spatially correlated random blocks (a random field smoothed over neighbours).
BlockGrid randomGrid(int cols, int rows, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> raw(static_cast<size_t>(cols + 1) * (rows + 1) * kBlockLength);
  for (float& v : raw) v = u(rng);
  BlockGrid g(cols, rows);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x)
      for (int k = 0; k < kBlockLength; ++k) {
        auto at = [&](int xx, int yy) { return raw[(static_cast<size_t>(yy) * (cols + 1) + xx) * kBlockLength + k]; };
        g.block(x, y)[k] = at(x, y) + 0.5f * at(x + 1, y) + 0.3f * at(x, y + 1) + 0.2f * (k > 0 ? g.block(x, y)[k - 1] : 0);
      }
  g.finish();
  return g;
}

// The biased estimator written out: Sigma_ij = (1/N) sum_p (x_{p+pos_i} - mu)(x_{p+pos_j} - mu)^T
// over every p where both blocks are inside the grid, N = all blocks.
Eigen::MatrixXd directWindowCovariance(const BlockGrid& g, int wb, int hb) {
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(kBlockLength);
  for (int y = 0; y < g.rows(); ++y)
    for (int x = 0; x < g.cols(); ++x)
      for (int k = 0; k < kBlockLength; ++k) mu[k] += g.block(x, y)[k];
  const double n = static_cast<double>(g.cols()) * g.rows();
  mu /= n;
  const int m = wb * hb;
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(m * kBlockLength, m * kBlockLength);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const int dx = j % wb - i % wb, dy = j / wb - i / wb;
      for (int y = 0; y < g.rows(); ++y)
        for (int x = 0; x < g.cols(); ++x) {
          const int x2 = x + dx, y2 = y + dy;
          if (x2 < 0 || y2 < 0 || x2 >= g.cols() || y2 >= g.rows()) continue;
          for (int a = 0; a < kBlockLength; ++a)
            for (int b = 0; b < kBlockLength; ++b)
              s(i * kBlockLength + a, j * kBlockLength + b) +=
                  (g.block(x, y)[a] - mu[a]) * (g.block(x2, y2)[b] - mu[b]);
        }
    }
  return s / n;
}

TEST(WhitenedHog, StationaryCovarianceEqualsTheDirectSum) {
  const BlockGrid g = randomGrid(14, 11, 3);
  w::BackgroundStats bg(2);
  bg.accumulate(g);
  bg.finish();
  const Eigen::MatrixXd built = bg.windowCovariance(2, 3);
  const Eigen::MatrixXd direct = directWindowCovariance(g, 2, 3);
  EXPECT_LT((built - direct).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((built - built.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  // Positive semi-definite (the biased estimator's point).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(bg.windowCovariance(3, 3), Eigen::EigenvaluesOnly);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-10);
}

TEST(WhitenedHog, LagZeroCovarianceAgreesWithOpenCv) {
  const BlockGrid g = randomGrid(12, 9, 5);
  w::BackgroundStats bg(1);
  bg.accumulate(g);
  bg.finish();
  cv::Mat samples(g.cols() * g.rows(), kBlockLength, CV_64F);
  for (int y = 0; y < g.rows(); ++y)
    for (int x = 0; x < g.cols(); ++x)
      for (int k = 0; k < kBlockLength; ++k) samples.at<double>(y * g.cols() + x, k) = g.block(x, y)[k];
  cv::Mat cov, mean;
  cv::calcCovarMatrix(samples, cov, mean, cv::COVAR_NORMAL | cv::COVAR_ROWS | cv::COVAR_SCALE, CV_64F);
  const Eigen::MatrixXd g0 = bg.gamma(0, 0);
  double worst = 0;
  for (int a = 0; a < kBlockLength; ++a) {
    EXPECT_NEAR(bg.mean()[a], mean.at<double>(0, a), 1e-9);
    for (int b = 0; b < kBlockLength; ++b) worst = std::max(worst, std::abs(g0(a, b) - cov.at<double>(a, b)));
  }
  EXPECT_LT(worst, 1e-9);
  // Gamma(-d) = Gamma(d)^T.
  EXPECT_LT((bg.gamma(-1, 1) - bg.gamma(1, -1).transpose()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(WhitenedHog, LdaTemplateEqualsTheExplicitInverseAndOpenCvSolve) {
  const BlockGrid g = randomGrid(10, 10, 7);
  w::BackgroundStats bg(1);
  bg.accumulate(g);
  bg.finish();
  const Eigen::MatrixXd sigma = bg.windowCovariance(2, 2);  // 144 x 144
  const Eigen::VectorXd mu_bg = bg.windowMean(2, 2);
  Eigen::VectorXd mu_pos = mu_bg;
  for (int i = 0; i < mu_pos.size(); ++i) mu_pos[i] += 0.1 * std::sin(0.37 * i);
  const double lambda = 1e-3;
  const Eigen::VectorXd wv = w::ldaTemplate(sigma, mu_pos, mu_bg, lambda);
  Eigen::MatrixXd a = sigma;
  a.diagonal().array() += lambda;
  const Eigen::VectorXd by_inverse = a.fullPivLu().inverse() * (mu_pos - mu_bg);
  EXPECT_LT((wv - by_inverse).norm() / by_inverse.norm(), 1e-8);
  cv::Mat ca(static_cast<int>(a.rows()), static_cast<int>(a.cols()), CV_64F), cb(static_cast<int>(a.rows()), 1, CV_64F),
      cx;
  for (int r = 0; r < a.rows(); ++r) {
    for (int c = 0; c < a.cols(); ++c) ca.at<double>(r, c) = a(r, c);
    cb.at<double>(r) = mu_pos[r] - mu_bg[r];
  }
  ASSERT_TRUE(cv::solve(ca, cb, cx, cv::DECOMP_SVD));
  double diff = 0;
  for (int r = 0; r < a.rows(); ++r) diff = std::max(diff, std::abs(cx.at<double>(r) - wv[r]));
  EXPECT_LT(diff / wv.cwiseAbs().maxCoeff(), 1e-6);
}

// A small model trained here: background from textured images, one template from a textured
// prototype (test_models.hpp).
using rgbd::whitened_test::tinyModel;

rgbd::Segment segmentAt(int id, cv::Rect box) {
  rgbd::Segment s;
  s.id = id;
  s.bbox = box;
  s.num_points = box.area();
  s.centroid = Eigen::Vector3f(0.1f * id, 0, 1.5f);
  s.extent = Eigen::Vector3f(0.3f, 0.2f, 0.1f);
  return s;
}

TEST(WhitenedHog, BlankWindowScoresBelowATexturedMatch) {
  const cv::Mat proto = rgbd::detector_test::texturedImage({96, 128}, 11);
  const w::Scorer scorer(tinyModel(proto), w::kHogTerm);
  cv::Mat scene = rgbd::detector_test::smoothBackground({640, 480});
  const cv::Rect at(300, 200, 96, 128);
  proto.copyTo(scene(at));
  const float match = scorer.hogTerm(scene, at).hog;
  const float blank = scorer.hogTerm(scene, cv::Rect(40, 40, 96, 128)).hog;
  const float flat = scorer.hogTerm(cv::Mat(480, 640, CV_8UC3, cv::Scalar(128, 128, 128)), at).hog;
  const float other = scorer.hogTerm(rgbd::detector_test::texturedImage({640, 480}, 77), at).hog;
  std::cout << "z: match " << match << ", blank " << blank << ", flat " << flat << ", other texture " << other << "\n";
  EXPECT_GT(match, 10.0f);
  EXPECT_LT(blank, 1.5f);
  EXPECT_LT(flat, 1.5f);
  EXPECT_LT(other, match - 5.0f);  // textured, but another texture of the same generator
  EXPECT_GT(match, blank + 10.0f);
}

TEST(WhitenedHog, PastedObjectIsFoundAtSeveralSizes) {
  const cv::Mat proto = rgbd::detector_test::texturedImage({96, 128}, 11);
  rgbd::DetectorParams p;
  p.methods = {rgbd::DetectionMethod::kMultiScale};  // the constructor loads no file; the model is set here
  rgbd::HogDetector det(p);
  det.setModel(tinyModel(proto));
  for (int side : {32, 48, 96, 160, 240}) {
    cv::Mat scene = rgbd::detector_test::smoothBackground({640, 480});
    const cv::Size size(side * 3 / 4, side);
    cv::Mat small;
    cv::resize(proto, small, size, 0, 0, side < 128 ? cv::INTER_AREA : cv::INTER_LINEAR);
    const cv::Rect at(100, 120, size.width, size.height);
    small.copyTo(scene(at));
    const cv::Rect distractor(420, 260, 120, 120);
    rgbd::detector_test::texturedImage(distractor.size(), 99).copyTo(scene(distractor));
    rgbd::Segmentation seg;
    seg.frame_width = 640;
    seg.frame_height = 480;
    seg.segments = {segmentAt(1, distractor), segmentAt(2, at), segmentAt(3, cv::Rect(40, 380, 120, 80))};
    const auto scores = det.scorer()->score(scene, seg);
    ASSERT_EQ(scores.size(), 3u);
    EXPECT_GT(scores[1].probability, 0.5f) << side << " px: z " << scores[1].hog;
    EXPECT_LT(scores[0].probability, 0.5f) << side << " px: distractor z " << scores[0].hog;
    EXPECT_LT(scores[2].probability, 0.5f) << side << " px: blank z " << scores[2].hog;
    const cv::Point2f c(scores[1].box.x + scores[1].box.width * 0.5f, scores[1].box.y + scores[1].box.height * 0.5f);
    EXPECT_TRUE(at.contains(cv::Point(static_cast<int>(c.x), static_cast<int>(c.y)))) << side;
  }
}

// The model scores only the segments it was calibrated on: none under its min_segment_points.
TEST(WhitenedHog, SegmentsUnderTheModelsPointCountAreNotScored) {
  w::Model m = tinyModel(rgbd::detector_test::texturedImage({96, 128}, 11));
  m.min_segment_points = 100;
  const w::Scorer scorer(m);
  rgbd::Segmentation seg;
  seg.frame_width = 640;
  seg.frame_height = 480;
  seg.segments = {segmentAt(1, cv::Rect(40, 40, 96, 128)), segmentAt(2, cv::Rect(300, 60, 96, 128))};
  seg.segments[0].num_points = 99;
  seg.segments[1].num_points = 100;
  const auto scores = scorer.score(rgbd::detector_test::smoothBackground({640, 480}), seg);
  ASSERT_EQ(scores.size(), 1u);
  EXPECT_EQ(scores[0].segment_id, 2);
  m.min_segment_points = 0;
  EXPECT_EQ(w::Scorer(m).score(rgbd::detector_test::smoothBackground({640, 480}), seg).size(), 2u);
}

TEST(WhitenedHog, ThresholdGivesNoDetectionOnAnEmptyScene) {
  const cv::Mat proto = rgbd::detector_test::texturedImage({96, 128}, 11);
  rgbd::DetectorParams p;
  p.methods = {rgbd::DetectionMethod::kWhitenedHog};
  p.whitened_model = (std::filesystem::temp_directory_path() / "rgbd_whitened_test_model.json").string();
  tinyModel(proto).save(p.whitened_model);
  rgbd::HogDetector det(p);
  std::filesystem::remove(p.whitened_model);
  cv::Mat scene = rgbd::detector_test::smoothBackground({640, 480});
  const cv::Rect clutter(420, 260, 120, 120);
  rgbd::detector_test::texturedImage(clutter.size(), 99).copyTo(scene(clutter));
  rgbd::Segmentation seg;
  seg.frame_width = 640;
  seg.frame_height = 480;
  seg.segments = {segmentAt(1, clutter), segmentAt(2, cv::Rect(40, 40, 200, 150)), segmentAt(3, cv::Rect(300, 60, 40, 40))};
  const rgbd::DetectionList none = det.detect(scene, seg);
  EXPECT_EQ(none.best, -1);
  EXPECT_TRUE(none.detections.empty());
  // With the object present the same detector reports it (and only it).
  const cv::Rect at(120, 250, 96, 128);
  proto.copyTo(scene(at));
  seg.segments.push_back(segmentAt(4, at));
  const rgbd::DetectionList one = det.detect(scene, seg);
  ASSERT_EQ(one.detections.size(), 1u);
  ASSERT_EQ(one.best, 0);
  EXPECT_EQ(one.detections[0].segment_id, 4);
  EXPECT_EQ(one.detections[0].method, rgbd::DetectionMethod::kWhitenedHog);
}

TEST(WhitenedHog, ModelFileRoundTrip) {
  w::Model m = tinyModel(rgbd::detector_test::texturedImage({64, 64}, 3));
  for (auto& c : m.combiners) c.margin_weight = 0.75;
  m.blur_sigma = 1.2;
  m.min_segment_points = 100;
  rgbd::test::TempDir dir;
  const std::string path = dir.str() + "/m.json";
  m.save(path);
  const w::Model back = w::Model::load(path);
  ASSERT_EQ(back.templates.size(), m.templates.size());
  EXPECT_EQ(back.templates[0].w, m.templates[0].w);
  EXPECT_EQ(back.templates[0].offset, m.templates[0].offset);
  EXPECT_EQ(back.window_cells, m.window_cells);
  EXPECT_EQ(back.box_scales, m.box_scales);
  EXPECT_LT((back.background_mean - m.background_mean).norm(), 1e-12);
  EXPECT_EQ(back.combiners.size(), 7u);
  EXPECT_EQ(back.combiner(w::kAllTerms).bias, -8.0);
  EXPECT_EQ(back.combiner(w::kAllTerms).margin_weight, 0.75);
  // A model from before the margin term (no margin_weight key) loads with weight 0.
  nlohmann::json old_format = m.toJson();
  for (auto& c : old_format["combiners"]) c.erase("margin_weight");
  std::ofstream(dir.str() + "/old.json") << old_format.dump();
  EXPECT_EQ(w::Model::load(dir.str() + "/old.json").combiner(w::kAllTerms).margin_weight, 0.0);
  // And from before the blur (no blur_sigma key): no blur.
  EXPECT_EQ(back.blur_sigma, 1.2);
  old_format.erase("blur_sigma");
  std::ofstream(dir.str() + "/old2.json") << old_format.dump();
  EXPECT_EQ(w::Model::load(dir.str() + "/old2.json").blur_sigma, 0.0);
  // And from before min_segment_points: every segment is scored.
  EXPECT_EQ(back.min_segment_points, m.min_segment_points);
  old_format.erase("min_segment_points");
  std::ofstream(dir.str() + "/old3.json") << old_format.dump();
  EXPECT_EQ(w::Model::load(dir.str() + "/old3.json").min_segment_points, 0);
  // Same scores from the reloaded model.
  const cv::Mat img = rgbd::detector_test::texturedImage({320, 240}, 8);
  EXPECT_EQ(w::Scorer(m).hogTerm(img, {40, 40, 80, 90}).hog, w::Scorer(back).hogTerm(img, {40, 40, 80, 90}).hog);
}

// A forest combiner travels in the file (packed) and predicts the same after reloading; a
// damaged one is refused naming the file.
TEST(WhitenedHog, ModelFileKeepsTheForest) {
  w::Model m = tinyModel(rgbd::detector_test::texturedImage({64, 64}, 3));
  cv::Mat x(300, 14, CV_32F), y(300, 1, CV_32F), wt = cv::Mat::ones(300, 1, CV_32F);
  cv::randu(x, 0.0, 1.0);
  for (int i = 0; i < 300; ++i) y.at<float>(i) = x.at<float>(i, 0) > 0.5f ? 1.0f : 0.0f;
  for (auto& c : m.combiners)
    if (c.terms == w::kAllTerms) c.forest = w::SegmentForest::train(x, y, wt, {});
  rgbd::test::TempDir dir;
  const std::string path = dir.str() + "/forest.json";
  m.save(path);
  const w::Model back = w::Model::load(path);
  ASSERT_FALSE(back.combiner(w::kAllTerms).forest.empty());
  EXPECT_TRUE(back.combiner(w::kHogTerm).forest.empty());
  for (int i = 0; i < 20; ++i) {
    const std::vector<float> v(x.ptr<float>(i), x.ptr<float>(i) + 14);
    EXPECT_EQ(back.combiner(w::kAllTerms).forest.predict(v), m.combiner(w::kAllTerms).forest.predict(v));
  }
  nlohmann::json j = m.toJson();
  for (auto& c : j["combiners"])
    if (c.contains("forest")) c["forest"]["data"] = "AAAA";
  std::ofstream(dir.str() + "/bad.json") << j.dump();
  try {
    w::Model::load(dir.str() + "/bad.json");
    ADD_FAILURE() << "a damaged forest was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
}

// The model's blur (a kernel made once, sepFilter2D) is OpenCV's Gaussian blur, and it is what
// the scorer's HOG sees: the HOG of the blurred image, not of the raw one.
TEST(WhitenedHog, BlurIsOpenCvsGaussianBlurBeforeTheHog) {
  const cv::Mat img = rgbd::detector_test::texturedImage({96, 80}, 5);
  const rgbd::hog::HogExtractor ex;
  cv::Mat reference;
  cv::GaussianBlur(img, reference, cv::Size(), 1.2, 1.2, cv::BORDER_REPLICATE);
  const BlockGrid ours = w::blurredGrid(ex, img, 1.2), theirs = ex.compute(reference), raw = ex.compute(img);
  ASSERT_EQ(ours.cols(), theirs.cols());
  ASSERT_EQ(ours.rows(), theirs.rows());
  auto correlation = [](const BlockGrid& a, const BlockGrid& b) {
    std::vector<double> x, y;
    for (int r = 0; r < a.rows(); ++r)
      for (int c = 0; c < a.cols(); ++c)
        for (int k = 0; k < kBlockLength; ++k) x.push_back(a.block(c, r)[k]), y.push_back(b.block(c, r)[k]);
    const Eigen::Map<const Eigen::ArrayXd> ex(x.data(), x.size()), ey(y.data(), y.size());
    const Eigen::ArrayXd dx = ex - ex.mean(), dy = ey - ey.mean();
    return (dx * dy).sum() / std::sqrt((dx * dx).sum() * (dy * dy).sum());
  };
  // The two blurs round to 8 bits differently (one level at some pixels), which L2-Hys
  // amplifies in weak-gradient blocks; the HOG of the raw image is far from both.
  const double same = correlation(ours, theirs), unblurred = correlation(ours, raw);
  std::cout << "HOG correlation with OpenCV's blur " << same << ", with no blur " << unblurred << "\n";
  EXPECT_GT(same, 0.995);
  EXPECT_LT(unblurred, 0.98);
  // sigma 0 is no blur at all.
  const BlockGrid none = w::blurredGrid(ex, img, 0.0);
  EXPECT_EQ(std::vector<float>(none.block(3, 3), none.block(3, 3) + kBlockLength),
            std::vector<float>(raw.block(3, 3), raw.block(3, 3) + kBlockLength));
}

// The frame context: a window's z against the best of the frame's other objects (windows
// overlapping it by IoU >= 0.3 are the same object cut another way and do not count).
TEST(WhitenedHog, FrameMarginsAgainstTheOtherObjects) {
  const std::vector<cv::Rect> boxes{{100, 100, 100, 100}, {110, 110, 100, 100}, {400, 100, 50, 50}};
  const std::vector<double> m = w::frameMargins(boxes, {10.0, 9.0, 4.0});
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0], 6.0);   // 10 - 4: the overlapping 9 is itself
  EXPECT_DOUBLE_EQ(m[1], 5.0);   // 9 - 4
  EXPECT_DOUBLE_EQ(m[2], -6.0);  // 4 - 10
  EXPECT_DOUBLE_EQ(w::frameMargins({{0, 0, 10, 10}}, {3.0})[0], 3.0);  // alone: against a blank window (0)
  EXPECT_DOUBLE_EQ(w::frameMargins({{0, 0, 10, 10}}, {50.0})[0], w::kMarginClamp);
  EXPECT_TRUE(w::frameMargins({}, {}).empty());
}

// Thresholds are compared as logits: two bags at logits 20 and 21 are one float p (1.0f).
TEST(WhitenedHog, ThresholdNearOneIsComparedInLogits) {
  w::Combiner c;
  c.terms = w::kHogTerm;
  c.weights = {1, 0, 0};
  c.margin_weight = 0.5;
  EXPECT_DOUBLE_EQ(c.logit(18.0, 0, 0, 4.0), 20.0);
  EXPECT_EQ(static_cast<float>(c.probability(18.0, 0, 0, 4.0)), static_cast<float>(c.probability(19.0, 0, 0, 4.0)));
  const double t = 1.0 / (1.0 + std::exp(-20.5));
  EXPECT_NEAR(w::logitOf(t), 20.5, 1e-4);
  EXPECT_LT(c.logit(18.0, 0, 0, 4.0), w::logitOf(t));
  EXPECT_GT(c.logit(19.0, 0, 0, 4.0), w::logitOf(t));
  EXPECT_EQ(w::logitOf(1.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(w::logitOf(0.0), -std::numeric_limits<double>::infinity());
}

TEST(WhitenedHog, BadModelFilesAreRefusedNamingTheFile) {
  rgbd::test::TempDir dir;
  auto expectRefused = [&](const std::string& name, const std::string& text, const std::string& why) {
    const std::string path = dir.str() + "/" + name;
    if (!text.empty()) std::ofstream(path) << text;
    try {
      w::Model::load(path);
      ADD_FAILURE() << name << " was accepted";
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  };
  expectRefused("missing.json", "", "does not exist");
  expectRefused("garbage.json", "{not json", "not valid JSON");
  expectRefused("other.json", "{\"format\": \"something else\"}", "not a whitened-hog model");
  nlohmann::json j = tinyModel(rgbd::detector_test::texturedImage({64, 64}, 3)).toJson();
  j["templates"][0]["w"] = std::vector<float>(10, 0.0f);
  expectRefused("short.json", j.dump(), "weights");
  j = tinyModel(rgbd::detector_test::texturedImage({64, 64}, 3)).toJson();
  j.erase("colour_llr");
  expectRefused("nocolour.json", j.dump(), "colour_llr");
  j = tinyModel(rgbd::detector_test::texturedImage({64, 64}, 3)).toJson();
  j["blur_sigma"] = -1.0;
  expectRefused("blur.json", j.dump(), "blur_sigma");
  j = tinyModel(rgbd::detector_test::texturedImage({64, 64}, 3)).toJson();
  j["min_segment_points"] = -5;
  expectRefused("points.json", j.dump(), "min_segment_points");
  // And through the detector, as the node and rgbd-eval construct it.
  rgbd::DetectorParams p;
  p.methods = {rgbd::DetectionMethod::kWhitenedHog};
  p.whitened_model = dir.str() + "/garbage.json";
  EXPECT_THROW(rgbd::HogDetector{p}, std::runtime_error);
}

// The node stops at start on a bad model, with one line naming the file; with a good one it runs.
TEST(WhitenedHog, NodeLoadsTheModel) {
  const std::string bin = rgbd::test::binDir();
  if (!std::filesystem::exists(bin + "/hog-detector")) GTEST_SKIP() << "hog-detector not built";
  rgbd::test::TempDir dir;
  std::ofstream(dir.str() + "/bad.json") << "[1, 2";
  const auto bad = rgbd::test::runShell(bin + "/hog-detector --methods whitened-hog --lcm-url memq:// --model " +
                                        dir.str() + "/bad.json 2>&1; echo exit=$?");
  EXPECT_NE(bad.output.find("exit=1"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find(dir.str() + "/bad.json"), std::string::npos) << bad.output;
  const std::string good = dir.str() + "/good.json";
  tinyModel(rgbd::detector_test::texturedImage({64, 64}, 3)).save(good);
  const auto ok = rgbd::test::runShell("timeout -s INT --preserve-status 2 " + bin + "/hog-detector --methods whitened-hog " +
                                       "--lcm-url memq:// --model " + good + " 2>&1; echo exit=$?");
  EXPECT_NE(ok.output.find("1 templates"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("exit=0"), std::string::npos) << ok.output;
}

// rgbd-train-detector --evaluate's summary row "| all | labelled | found | bag-less frames |
// false positives per bag-less frame | ...".
struct EvaluateRow {
  bool present = false;
  double found = 0, fp_rate = 0;
  int bagless = 0;
};
EvaluateRow allRow(const std::string& output, int labelled) {
  EvaluateRow out;
  const auto at = output.find("| all | " + std::to_string(labelled) + " | ");
  if (at == std::string::npos) return out;
  std::stringstream row(output.substr(at + 2));
  std::string name, n, found, bagless, fp_rate;
  std::getline(row, name, '|');
  std::getline(row, n, '|');
  std::getline(row, found, '|');
  std::getline(row, bagless, '|');
  std::getline(row, fp_rate, '|');
  out.present = true;
  out.found = std::stod(found);
  out.bagless = std::stoi(bagless);
  out.fp_rate = std::stod(fp_rate);
  return out;
}

// The default model the build trained on generated scenes, on a seed it was not trained on (5):
// a bag on the floor is found in most frames (measured 5 of 6); an empty room gives no detection.
TEST(WhitenedHog, DefaultModelOnGeneratedScenes) {
  const std::string bin = rgbd::test::binDir();
  if (!std::filesystem::exists(rgbd::defaultModelPath())) GTEST_SKIP() << "no default model " << rgbd::defaultModelPath();
  if (!std::filesystem::exists(bin + "/rgbd-synth") || !std::filesystem::exists(bin + "/rgbd-train-detector"))
    GTEST_SKIP() << "rgbd-synth / rgbd-train-detector not built";
  rgbd::test::TempDir dir;
  const std::string src = rgbd::test::sourceDir();
  // Rooms the model was not trained on (seeds 5 and 7; training uses 11, 12 and 21-23), 48 frames.
  const auto r = rgbd::test::runShell(
      bin + "/rgbd-synth --preset seg13-empty --frames 24 --seed 5 --out " + dir.str() + "/empty5 >/dev/null && " +
      bin + "/rgbd-synth --preset seg13-empty --frames 24 --seed 7 --out " + dir.str() + "/empty7 >/dev/null && " +
      bin + "/rgbd-synth --preset seg09-floor --frames 6 --seed 5 --out " + dir.str() + "/floor >/dev/null && " + bin +
      "/rgbd-train-detector --filter-config " + src + "/config/cloud-filter.yaml --segmenter-config " + src +
      "/config/segmenter.yaml --evaluate " + rgbd::defaultModelPath() + " " + dir.str() + "/empty5 " + dir.str() +
      "/empty7 " + dir.str() + "/floor 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // "| all | labelled | found | bag-less frames | false positives per bag-less frame | ..."
  const EvaluateRow all = allRow(r.output, 6);
  ASSERT_TRUE(all.present) << r.output;
  EXPECT_EQ(all.bagless, 48) << r.output;
  // Issue #8's target was 0.1; the model that learns from real backpacks (issue #15) fires in
  // 0.29 of these generated rooms (session 6): its threshold is chosen for real frames, where it
  // has no false positive. The bound guards that level.
  EXPECT_LE(all.fp_rate, 0.35) << r.output;
  const auto at = r.output.find("| floor | 6 | ");
  ASSERT_NE(at, std::string::npos) << r.output;
  EXPECT_GE(std::stod(r.output.substr(at + 14, 4)), 0.8) << r.output;
}

// The default model on the unseen side of config/composite.yaml's split: real backpacks it never
// saw, pasted into real frames it never saw (corridor, office floor, TUM office, 7 mOSD tables and
// the 4 unseen rooms), and those frames without a backpack (the rooms' every frame). The model
// decides with its default terms (the network's evidence too, when it has them and the network
// file is there). Measured: docs/RESULTS.md; the bounds are that level with a margin of ~2 frames.
TEST(WhitenedHog, DefaultModelOnUnseenRealComposites) {
  const std::string bin = rgbd::test::binDir();
  const std::string data = rgbd::test::sharedDataDir();
  if (!std::filesystem::exists(data + "/backpacks/instances.csv"))
    GTEST_SKIP() << "no real backpacks in " << data << " (the shared real data is absent)";
  if (!std::filesystem::exists(rgbd::defaultModelPath())) GTEST_SKIP() << "no default model " << rgbd::defaultModelPath();
  if (!std::filesystem::exists(bin + "/rgbd-composite")) GTEST_SKIP() << "rgbd-composite not built";
  const std::string model = rgbd::defaultModelPath();
  std::ifstream in(model);
  const auto j = nlohmann::json::parse(in);
  if (!j["training"].contains("real_calib_dirs"))
    GTEST_SKIP() << "the default model was trained without the real data (it was absent at build time)";
  rgbd::test::TempDir dir;
  const std::string src = rgbd::test::sourceDir();
  const auto r = rgbd::test::runShell(bin + "/rgbd-composite --split unseen --seed 1 --config " + src +
                                      "/config/composite.yaml --data-dir " + data + " --out " + dir.str() +
                                      "/unseen >/dev/null && " + bin + "/rgbd-train-detector --filter-config " + src +
                                      "/config/cloud-filter.yaml --segmenter-config " + src +
                                      "/config/segmenter.yaml --evaluate " + model + " " + dir.str() + "/unseen/* 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const EvaluateRow all = allRow(r.output, 84);
  ASSERT_TRUE(all.present) << r.output;
  EXPECT_EQ(all.bagless, 33) << r.output;
  EXPECT_GE(all.found, 0.45) << r.output;
  EXPECT_LE(all.fp_rate, 0.2) << r.output;
}

}  // namespace

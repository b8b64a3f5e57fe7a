// Trainer's options, first pass (background statistics, positive and negative windows) and
// templates. The second and third passes (calibration, terms, combiners) are in
// trainer_calibration.cpp.
#include "rgbd/training/trainer.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "rgbd/detection_metrics.hpp"

namespace rgbd::training {

namespace w = rgbd::whitened;

bool isNegative(const cv::Rect& box, const std::vector<cv::Rect>& labels) {
  double best_iou = 0;
  for (const cv::Rect& l : labels) best_iou = std::max(best_iou, boxIou(box, l));
  return !centreInside(box, labels) && best_iou < 0.1;
}

Trainer::Trainer(TrainerOptions options)
    : options_(std::move(options)), background_(std::max(1, options_.window_cells - 2)) {
  if (options_.window_cells < 3 || options_.window_cells > 12)
    throw std::invalid_argument("window_cells must be 3..12, got " + std::to_string(options_.window_cells));
  if (options_.margin_cells < 0 || options_.margin_cells > 4)
    throw std::invalid_argument("margin_cells must be 0..4, got " + std::to_string(options_.margin_cells));
  if (options_.box_scales.empty()) throw std::invalid_argument("box_scales is empty");
  if (options_.hog_term != "lda" && options_.hog_term != "logistic")
    throw std::invalid_argument("hog_term must be lda or logistic, got '" + options_.hog_term + "'");
  if (!(options_.hog_ridge > 0)) throw std::invalid_argument("hog_ridge must be > 0");
  if (options_.photo_folds < 0 || options_.photo_folds > 20)
    throw std::invalid_argument("photo_folds must be 0..20, got " + std::to_string(options_.photo_folds));
  if (options_.photo_folds > 0 && (options_.hog_term != "lda" || options_.real_clusters <= 0))
    throw std::invalid_argument("photo_folds needs the LDA hog term with real clusters (it rebuilds them per fold)");
  model_.window_cells = options_.window_cells;
  model_.margin_cells = options_.margin_cells;
  model_.box_scales = options_.box_scales;
  model_.blur_sigma = options_.blur_sigma;
  model_.min_segment_points = options_.min_segment_points;
}

void Trainer::addBackground(const cv::Mat& color) {
  background_.accumulate(w::blurredGrid(extractor_, color, model_.blur_sigma));
  cv::Mat half;
  cv::resize(color, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);  // coarser: larger objects' statistics
  background_.accumulate(w::blurredGrid(extractor_, half, model_.blur_sigma));
  ++counts_.background_frames;
}

void Trainer::addPositives(const cv::Mat& color, const std::vector<cv::Rect>& boxes, bool real, bool flip,
                           const std::string& photo) {
  const int blocks = model_.blocksPerSide(), wc = options_.window_cells, mc = options_.margin_cells;
  auto& pool = real ? real_pos_ : generated_pos_;
  auto& aspect = real ? real_aspect_ : generated_aspect_;
  auto& light = real ? real_light_ : generated_light_;
  cv::Mat mirrored;
  if (flip) cv::flip(color, mirrored, 1);
  for (const cv::Rect& box : boxes) {
    if (std::min(box.width, box.height) < options_.min_label_side) continue;
    cv::Mat lab;  // the box's lightness names its template cluster; a mirror has the same
    cv::cvtColor(color(box & cv::Rect(0, 0, color.cols, color.rows)), lab, cv::COLOR_RGB2Lab);
    const double box_light = cv::mean(lab)[0] * 100.0 / 255.0;
    for (int f = 0; f < (flip ? 2 : 1); ++f) {
      const cv::Rect b = f == 0 ? box : cv::Rect(color.cols - box.x - box.width, box.y, box.width, box.height);
      const auto grid = w::canonicalGrid(extractor_, f == 0 ? color : mirrored, b, wc, mc, model_.blur_sigma);
      if (grid.empty()) continue;
      pool.push_back(w::windowVector(grid, mc, mc, blocks));
      aspect.push_back(static_cast<double>(box.width) / box.height);
      light.push_back(box_light);
      if (real) real_photo_.push_back(photo);
    }
  }
}

void Trainer::addPhotoTemplate(const Prototype& photo, const std::string& name) {
  const int mc = options_.margin_cells;
  const auto grid = w::canonicalGrid(extractor_, photo.image, cv::Rect(0, 0, photo.image.cols, photo.image.rows),
                                     options_.window_cells, mc, model_.blur_sigma);
  photo_templates_.emplace_back(name, w::windowVector(grid, mc, mc, model_.blocksPerSide()));
}

void Trainer::addNegatives(const cv::Mat& color, const Segmentation& seg, const std::vector<cv::Rect>& labels) {
  const int mc = options_.margin_cells;
  const cv::Rect image(0, 0, color.cols, color.rows);
  for (const Segment& s : seg.segments) {
    const cv::Rect box = s.bbox & image;
    if (std::min(box.width, box.height) < options_.min_segment_side || s.num_points < model_.min_segment_points ||
        !isNegative(box, labels))
      continue;
    const auto grid = w::canonicalGrid(extractor_, color, box, options_.window_cells, mc, model_.blur_sigma);
    if (!grid.empty()) negative_windows_.push_back(w::windowVector(grid, mc, mc, model_.blocksPerSide()));
  }
}

w::Template Trainer::makeTemplate(const std::string& name, const Eigen::VectorXd& mu_pos, int examples) const {
  const Eigen::VectorXd wv = llt_.solve(mu_pos - mu_bg_);
  w::Template t;
  t.name = name;
  t.w = wv.cast<float>();
  t.offset = static_cast<float>(wv.dot(mu_bg_));
  t.norm = static_cast<float>(std::sqrt(std::max(wv.dot(mu_pos - mu_bg_), 1e-12)));
  t.examples = examples;
  return t;
}

std::vector<w::Template> Trainer::clusteredTemplates(bool real, int clusters,
                                                     const std::function<bool(size_t)>& keep) const {
  const auto& pool = real ? real_pos_ : generated_pos_;
  const auto& aspect = real ? real_aspect_ : generated_aspect_;
  const auto& light = real ? real_light_ : generated_light_;
  std::vector<size_t> rows;
  for (size_t i = 0; i < pool.size(); ++i)
    if (keep(i)) rows.push_back(i);
  if (rows.size() < static_cast<size_t>(clusters))
    throw std::runtime_error("only " + std::to_string(rows.size()) + " " + (real ? "real" : "generated") +
                             " positives for " + std::to_string(clusters) +
                             " clusters: more frames or fewer clusters");
  cv::Mat data(static_cast<int>(rows.size()), static_cast<int>(pool[0].size()), CV_32F);
  for (int r = 0; r < data.rows; ++r) {
    const Eigen::VectorXf& v = pool[rows[static_cast<size_t>(r)]];
    std::copy(v.data(), v.data() + v.size(), data.ptr<float>(r));
  }
  cv::Mat labels, centres;
  cv::setRNGSeed(12345);  // deterministic k-means++ seeding
  cv::kmeans(data, clusters, labels, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-4), 3,
             cv::KMEANS_PP_CENTERS, centres);
  std::vector<w::Template> out;
  for (int k = 0; k < clusters; ++k) {
    int n = 0;
    double a = 0, l = 0;
    for (int r = 0; r < data.rows; ++r)
      if (labels.at<int>(r) == k) ++n, a += aspect[rows[r]], l += light[rows[r]];
    if (n == 0) continue;
    const Eigen::VectorXd mu = Eigen::Map<const Eigen::VectorXf>(centres.ptr<float>(k), centres.cols).cast<double>();
    char name[96];
    if (real)
      std::snprintf(name, sizeof name, "real-%d: %d boxes, box w/h %.2f, L* %.0f", k, n, a / n, l / n);
    else
      std::snprintf(name, sizeof name, "generated-%d: %d bags, box w/h %.2f, L* %.0f", k, n, a / n, l / n);
    out.push_back(makeTemplate(name, mu, n));
  }
  return out;
}

// Cross-fitting (photo_folds): per fold, the model's templates with the real clusters (from
// `first_real_template` on) rebuilt without the fold's photos, and a HOG-only scorer of them.
void Trainer::buildPhotoFolds(size_t first_real_template) {
  std::vector<std::string> photos;
  for (const std::string& p : real_photo_)
    if (!p.empty()) photos.push_back(p);
  std::sort(photos.begin(), photos.end());
  photos.erase(std::unique(photos.begin(), photos.end()), photos.end());
  if (static_cast<int>(photos.size()) < options_.photo_folds)
    throw std::runtime_error("photo_folds " + std::to_string(options_.photo_folds) +
                             " but the real positives come from " + std::to_string(photos.size()) +
                             " known photos (composites.csv, instances.csv)");
  for (size_t i = 0; i < photos.size(); ++i) photo_fold_[photos[i]] = static_cast<int>(i) % options_.photo_folds;
  for (int f = 0; f < options_.photo_folds; ++f) {
    w::Model m = model_;
    m.templates.resize(first_real_template);
    for (w::Template& t : clusteredTemplates(true, options_.real_clusters, [&](size_t i) {
           const auto it = photo_fold_.find(real_photo_[i]);
           return it == photo_fold_.end() || it->second != f;
         }))
      m.templates.push_back(std::move(t));
    fold_hog_only_.push_back(std::make_unique<w::Scorer>(std::move(m), w::kHogTerm, options_.min_segment_side));
  }
  spdlog::info("cross-fitting: {} photos of the real positives in {} folds", photos.size(), options_.photo_folds);
}

// One template that tells the positives from real clutter: a logistic regression on the window
// descriptors, rescaled so that the negatives' scores have mean 0 and sd 1 (z as for LDA).
void Trainer::addLogisticTemplate() {
  std::vector<const Eigen::VectorXf*> pos;
  for (const auto* pool : {&generated_pos_, &real_pos_})
    for (const auto& v : *pool) pos.push_back(&v);
  for (const auto& pt : photo_templates_) pos.push_back(&pt.second);
  if (pos.empty() || negative_windows_.size() < 10)
    throw std::runtime_error("hog term 'logistic': " + std::to_string(pos.size()) + " positive and " +
                             std::to_string(negative_windows_.size()) +
                             " negative windows; it needs positives and >= 10 negatives (segments of real frames: "
                             "--real-templates)");
  const int n = static_cast<int>(pos.size() + negative_windows_.size()), d = model_.descriptorLength();
  Eigen::MatrixXd x(n, d);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  for (size_t i = 0; i < pos.size(); ++i) x.row(i) = pos[i]->cast<double>().transpose(), y[i] = 1;
  for (size_t i = 0; i < negative_windows_.size(); ++i)
    x.row(pos.size() + i) = negative_windows_[i].cast<double>().transpose();
  Eigen::VectorXd beta;
  fitLogistic(x, y, beta, options_.hog_ridge);
  const Eigen::VectorXd wv = beta.tail(d);
  const Eigen::VectorXd neg_scores = x.bottomRows(negative_windows_.size()) * wv;
  const double mean = neg_scores.mean();
  const double sd = std::sqrt(std::max((neg_scores.array() - mean).square().mean(), 1e-12));
  w::Template t;
  char name[128];
  std::snprintf(name, sizeof name, "logistic: %zu positive and %zu negative windows, ridge %g", pos.size(),
                negative_windows_.size(), options_.hog_ridge);
  t.name = name;
  t.w = wv.cast<float>();
  t.offset = static_cast<float>(mean);
  t.norm = static_cast<float>(sd);
  t.examples = static_cast<int>(pos.size());
  model_.templates.push_back(std::move(t));
}

void Trainer::buildTemplates() {
  if (templates_built_) throw std::logic_error("buildTemplates() called twice");
  background_.finish();
  spdlog::info("background: {} frames ({} blocks); {} generated and {} real positive windows",
               counts_.background_frames, background_.blocks(), generated_pos_.size(), real_pos_.size());
  const int blocks = model_.blocksPerSide();
  const Eigen::MatrixXd sigma = background_.windowCovariance(blocks, blocks);
  mu_bg_ = background_.windowMean(blocks, blocks);
  // The stationary construction need not be positive definite from finite frames: the
  // regulariser doubles until it is (logged).
  model_.lambda = options_.lambda_factor * background_.gamma(0, 0).diagonal().mean();
  for (int attempt = 0;; ++attempt) {
    Eigen::MatrixXd reg = sigma;
    reg.diagonal().array() += model_.lambda;
    llt_.compute(reg);
    if (llt_.info() == Eigen::Success) break;
    if (attempt == 20) throw std::runtime_error("background covariance not positive definite");
    model_.lambda *= 2;
    spdlog::info("covariance not positive definite; lambda raised to {:.3g}", model_.lambda);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sigma, Eigen::EigenvaluesOnly);
  spdlog::info("window covariance {}x{}: eigenvalues {:.3g} .. {:.3g}, lambda {:.3g}", sigma.rows(), sigma.cols(),
               es.eigenvalues().minCoeff(), es.eigenvalues().maxCoeff(), model_.lambda);
  model_.background_mean = background_.mean();
  model_.background_cov0 = background_.gamma(0, 0);
  size_t first_real = 0;  // the real clusters' first template (photo_folds rebuilds them)
  if (options_.hog_term == "logistic") {
    addLogisticTemplate();
  } else {
    auto all = [](size_t) { return true; };
    if (options_.clusters > 0)
      for (w::Template& t : clusteredTemplates(false, options_.clusters, all)) model_.templates.push_back(std::move(t));
    for (const auto& [name, v] : photo_templates_) model_.templates.push_back(makeTemplate(name, v.cast<double>(), 1));
    first_real = model_.templates.size();
    if (options_.real_clusters > 0 && !real_pos_.empty())
      for (w::Template& t : clusteredTemplates(true, options_.real_clusters, all))
        model_.templates.push_back(std::move(t));
  }
  if (model_.templates.empty()) throw std::runtime_error("no templates: no positives and no photos");
  for (const auto& t : model_.templates) spdlog::info("template {} (norm {:.2f})", t.name, t.norm);
  counts_.generated_positives = static_cast<int>(generated_pos_.size());
  counts_.real_positives = static_cast<int>(real_pos_.size());
  // The second pass scores segments by the HOG term alone.
  model_.shape.assign(4, w::GaussianRatio{});
  model_.colour_llr.assign(w::kColourBins, 0.0);
  w::Combiner hog_only;
  hog_only.terms = w::kHogTerm;
  hog_only.weights = {1, 0, 0};
  hog_only.bias = 0;
  hog_only.threshold = 0;
  model_.combiners = {hog_only};
  hog_only_ = std::make_unique<w::Scorer>(model_, w::kHogTerm, options_.min_segment_side);
  if (options_.photo_folds > 0) buildPhotoFolds(first_real);
  templates_built_ = true;
}

}  // namespace rgbd::training

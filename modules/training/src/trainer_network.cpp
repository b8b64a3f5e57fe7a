// Trainer's fourth pass (issue #32): the network's terms, from the calibration segments that came
// with dnn-detector's evidence.
//   first:  the embedding's logistic model (class-balanced, ridge network_ridge on standardised
//           values) on every segment the network looked at, bag against other; for the
//           combiners, each segment's embedding logit comes from a model fitted without its
//           scene's fold and without its photo's fold (K x K fits), so that a calibration bag
//           scores as a bag the model never saw would;
//   second: per subset of terms with the network's, a class-balanced logistic regression of the
//           segments over the terms (z, shape, colour, margin; the embedding logit; the backpack,
//           handbag and suitcase log-odds), then its threshold on each frame's best hypothesis,
//           as for the other combiners. Only the segments the network looked at are candidates.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "rgbd/training/trainer.hpp"

namespace rgbd::training {

namespace w = rgbd::whitened;

namespace {

// The subsets with the network's terms that the trainer fits (the ablation's rows): all terms;
// the image and geometry terms with each network term; the network with shape and colour (no
// HOG); the network alone.
constexpr int kNetworkSubsets[] = {w::kEveryTerm, w::kAllTerms | w::kNetScoresTerm, w::kAllTerms | w::kNetEmbeddingTerm,
                                   w::kShapeTerm | w::kColourTerm | w::kNetworkTerms, w::kNetworkTerms};

// Each value's mean and standard deviation over the rows (sd floored, so a constant value stays 0).
void standardise(const std::vector<const SegmentSample*>& rows, std::vector<float>& mean, std::vector<float>& scale) {
  const size_t d = rows.front()->embedding.size();
  std::vector<double> sum(d, 0.0), sq(d, 0.0);
  for (const SegmentSample* s : rows)
    for (size_t k = 0; k < d; ++k) sum[k] += s->embedding[k], sq[k] += double(s->embedding[k]) * s->embedding[k];
  mean.assign(d, 0.0f);
  scale.assign(d, 1.0f);
  const double n = static_cast<double>(rows.size());
  for (size_t k = 0; k < d; ++k) {
    const double m = sum[k] / n, var = std::max(0.0, sq[k] / n - m * m);
    mean[k] = static_cast<float>(m);
    scale[k] = static_cast<float>(std::max(std::sqrt(var), 1e-3));
  }
}

// The embedding model fitted on the rows that `keep` passes (positive or negative rows only).
w::NetworkTerm fitEmbedding(const std::vector<const SegmentSample*>& rows, const std::function<bool(size_t)>& keep,
                            const std::vector<float>& mean, const std::vector<float>& scale, double ridge) {
  std::vector<size_t> use;
  for (size_t i = 0; i < rows.size(); ++i)
    if (keep(i)) use.push_back(i);
  const size_t d = mean.size();
  Eigen::MatrixXd x(use.size(), d);
  Eigen::VectorXd y(use.size());
  for (size_t r = 0; r < use.size(); ++r) {
    const SegmentSample& s = *rows[use[r]];
    for (size_t k = 0; k < d; ++k) x(r, k) = (s.embedding[k] - mean[k]) / scale[k];
    y[r] = s.positive ? 1 : 0;
  }
  Eigen::VectorXd beta;
  fitLogistic(x, y, beta, ridge);
  w::NetworkTerm t;
  t.mean = mean;
  t.scale = scale;
  t.bias = beta[0];
  for (size_t k = 0; k < d; ++k) t.weights.push_back(static_cast<float>(beta[k + 1]));
  return t;
}

// The combiner's inputs of a sample for the subset `terms`, in Combiner order.
std::vector<double> networkInputs(const SegmentSample& s, int terms) {
  std::vector<double> v;
  if (terms & w::kHogTerm) v.push_back(s.hog);
  if (terms & w::kShapeTerm) v.push_back(s.shape);
  if (terms & w::kColourTerm) v.push_back(s.colour);
  if (terms & w::kHogTerm) v.push_back(s.margin);
  if (terms & w::kNetEmbeddingTerm) v.push_back(s.net.embedding);
  if (terms & w::kNetScoresTerm) v.insert(v.end(), {s.net.backpack, s.net.handbag, s.net.suitcase});
  return v;
}

}  // namespace

std::vector<double> Trainer::crossFittedEmbeddingLogits() const {
  std::vector<const SegmentSample*> rows;
  for (const SegmentSample& s : samples_)
    if (s.has_evidence && (s.positive || s.negative)) rows.push_back(&s);
  std::vector<float> mean, scale;
  standardise(rows, mean, scale);
  // Folds: a scene's by its group, a photo's by its order among the calibration's photos.
  const int k = std::max(1, options_.network_folds);
  // By photo only when there are enough photos to deal into the folds (rgbd-teach may have one).
  std::map<std::string, int> photo_fold;
  for (const SegmentSample* s : rows)
    if (s->positive && !frames_[s->frame].photo.empty()) photo_fold[frames_[s->frame].photo] = 0;
  if (static_cast<int>(photo_fold.size()) < k) photo_fold.clear();
  int next = 0;
  for (auto& [photo, fold] : photo_fold) fold = next++ % k;
  const auto sceneFold = [&](const SegmentSample& s) { return frames_[s.frame].group % k; };
  const auto photoFold = [&](const SegmentSample& s) {
    const auto it = photo_fold.find(frames_[s.frame].photo);
    return it == photo_fold.end() ? -1 : it->second;
  };
  std::vector<double> sum(samples_.size(), 0.0);
  std::vector<int> count(samples_.size(), 0);
  const int photo_folds = photo_fold.empty() ? 1 : k;
  for (int sk = 0; sk < k; ++sk)
    for (int pk = 0; pk < photo_folds; ++pk) {
      // Fitted without the scene fold and without the photo fold; scores that scene fold's segments
      // whose photo is of that photo fold (or that have no photo: bare frames, generated scenes).
      const auto keep = [&](size_t i) {
        return sceneFold(*rows[i]) != sk && (photo_fold.empty() || photoFold(*rows[i]) != pk);
      };
      int pos = 0, neg = 0;
      for (size_t i = 0; i < rows.size(); ++i)
        if (keep(i)) rows[i]->positive ? ++pos : ++neg;
      if (pos < 3 || neg < 3) continue;  // nothing to learn from: those segments keep logit 0
      const w::NetworkTerm t = fitEmbedding(rows, keep, mean, scale, options_.network_ridge);
      for (size_t i = 0; i < samples_.size(); ++i) {
        const SegmentSample& s = samples_[i];
        if (!s.has_evidence || sceneFold(s) != sk || (!photo_fold.empty() && photoFold(s) >= 0 && photoFold(s) != pk))
          continue;
        sum[i] += t.embeddingLogit(s.embedding);
        ++count[i];
      }
    }
  for (size_t i = 0; i < sum.size(); ++i) sum[i] = count[i] ? sum[i] / count[i] : 0.0;
  return sum;
}

w::Combiner Trainer::fitNetworkCombiner(int terms, nlohmann::json& subsets) const {
  std::vector<const SegmentSample*> train;
  for (const SegmentSample& s : samples_)
    if (s.has_evidence && (s.positive || s.negative)) train.push_back(&s);
  const size_t d = networkInputs(*train.front(), terms).size();
  Eigen::MatrixXd x(train.size(), d);
  Eigen::VectorXd y(train.size());
  for (size_t i = 0; i < train.size(); ++i) {
    const std::vector<double> v = networkInputs(*train[i], terms);
    for (size_t c = 0; c < d; ++c) x(i, c) = v[c];
    y[i] = train[i]->positive ? 1 : 0;
  }
  Eigen::VectorXd beta;
  fitLogistic(x, y, beta);
  w::Combiner cb;
  cb.terms = terms;
  cb.bias = beta[0];
  int c = 1;
  if (terms & w::kHogTerm) cb.weights[0] = beta[c++];
  if (terms & w::kShapeTerm) cb.weights[1] = beta[c++];
  if (terms & w::kColourTerm) cb.weights[2] = beta[c++];
  if (terms & w::kHogTerm) cb.margin_weight = beta[c++];
  if (terms & w::kNetEmbeddingTerm) cb.network_weights[0] = beta[c++];
  if (terms & w::kNetScoresTerm)
    for (int k = 1; k <= 3; ++k) cb.network_weights[k] = beta[c++];
  // The threshold over the frames' best hypotheses; only the segments the network looked at are
  // candidates (as in the detector).
  std::vector<double> logits;
  for (const SegmentSample& s : samples_)
    logits.push_back(s.has_evidence ? cb.logit(s.hog, s.shape, s.colour, s.margin, s.net) : -1e300);
  const ThresholdChoice best = chooseThreshold(logits, samples_, frames_, options_.objective);
  spdlog::info("terms {}: network weights embedding {:.3f} backpack {:.3f} handbag {:.3f} suitcase {:.3f}",
               w::termsName(terms), cb.network_weights[0], cb.network_weights[1], cb.network_weights[2],
               cb.network_weights[3]);
  return withThreshold(cb, best, subsets);
}

void Trainer::fitNetworkTerm(nlohmann::json& subsets) {
  model_.network = {};
  if (options_.network_features.empty()) return;
  std::vector<const SegmentSample*> rows;
  int positives = 0;
  for (const SegmentSample& s : samples_)
    if (s.has_evidence && (s.positive || s.negative)) rows.push_back(&s), positives += s.positive;
  if (positives < 5 || static_cast<int>(rows.size()) - positives < 5) {
    spdlog::warn("network term: {} bag and {} other segments with evidence: too few, no network term", positives,
                 rows.size() - positives);
    return;
  }
  // First: the cross-fitted embedding logits for the combiners, then the model on every segment.
  const std::vector<double> oof = crossFittedEmbeddingLogits();
  for (size_t i = 0; i < samples_.size(); ++i) samples_[i].net.embedding = oof[i];
  std::vector<float> mean, scale;
  standardise(rows, mean, scale);
  model_.network = fitEmbedding(rows, [](size_t) { return true; }, mean, scale, options_.network_ridge);
  model_.network.features = options_.network_features;
  spdlog::info("network term: embedding model on {} segments ({} bags), cross-fitted {} x {}", rows.size(), positives,
               options_.network_folds, options_.network_folds);
  // Second: the combiners with the network's terms.
  for (int terms : kNetworkSubsets) model_.combiners.push_back(fitNetworkCombiner(terms, subsets));
  model_.default_terms = options_.default_terms == "auto" ? w::kEveryTerm : w::parseTerms(options_.default_terms);
  model_.combiner(model_.default_terms);  // throws when the subset was not fitted
}

}  // namespace rgbd::training

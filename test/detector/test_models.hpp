#pragma once
// Small whitened-hog models built in the tests: tinyModel, one LDA template of a textured
// prototype against textured backgrounds (p > 0.5 exactly when z > 8), and networkModel, the
// same with a network term and a combiner that uses it.
#include <cmath>

#include "rgbd/hog_detector/whitened.hpp"
#include "test_images.hpp"

namespace rgbd::whitened_test {

namespace w = whitened;

/// One LDA template of `prototype` against textured backgrounds; seven combiners, p > 0.5 when z > 8.
inline whitened::Model tinyModel(const cv::Mat& prototype) {
  const hog::HogExtractor ex;
  w::Model m;
  w::BackgroundStats bg(m.blocksPerSide() - 1);
  for (unsigned s = 1; s <= 3; ++s) bg.accumulate(ex.compute(detector_test::texturedImage({320, 240}, 100 + s)));
  bg.accumulate(ex.compute(detector_test::smoothBackground({320, 240})));
  bg.finish();
  const int b = m.blocksPerSide();
  const auto grid = w::canonicalGrid(ex, prototype, cv::Rect(0, 0, prototype.cols, prototype.rows), m.window_cells,
                                     m.margin_cells);
  const Eigen::VectorXd mu_pos = w::windowVector(grid, m.margin_cells, m.margin_cells, b).cast<double>();
  const Eigen::VectorXd mu_bg = bg.windowMean(b, b);
  m.lambda = 0.01 * bg.gamma(0, 0).diagonal().mean();
  const Eigen::VectorXd wv = w::ldaTemplate(bg.windowCovariance(b, b), mu_pos, mu_bg, m.lambda);
  w::Template t;
  t.name = "textured";
  t.w = wv.cast<float>();
  t.offset = static_cast<float>(wv.dot(mu_bg));
  t.norm = static_cast<float>(std::sqrt(wv.dot(mu_pos - mu_bg)));
  m.templates.push_back(t);
  m.background_mean = bg.mean();
  m.background_cov0 = bg.gamma(0, 0);
  m.shape.assign(4, w::GaussianRatio{});
  for (int k = 0; k < 4; ++k) m.shape[k].feature = w::kShapeFeatureNames[k];
  m.colour_llr.assign(w::kColourBins, 0.0);
  // p > 0.5 exactly when z > 8 (the few textured background images here are close to the
  // prototype's own generator: another texture scores up to ~6).
  for (int terms = 1; terms <= w::kAllTerms; ++terms) {
    w::Combiner c;
    c.terms = terms;
    c.weights = {1, 0, 0};
    c.bias = -8.0;
    c.threshold = 0.5;
    m.combiners.push_back(c);
  }
  return m;
}

/// tinyModel's seven combiners plus one with the network: the embedding's logit (its first value,
/// standardised) weighs 2, the backpack score's log-odds 1; features "test-crops".
inline whitened::Model networkModel() {
  whitened::Model m = tinyModel(detector_test::texturedImage({96, 128}, 11));
  m.network.features = "test-crops";
  m.network.mean = {1.0f, 0.0f};
  m.network.scale = {2.0f, 1.0f};
  m.network.weights = {1.0f, 0.0f};
  m.network.bias = -0.5;
  whitened::Combiner c;
  c.terms = whitened::kAllTerms | whitened::kNetworkTerms;
  c.weights = {1, 0, 0};
  c.network_weights = {2, 1, 0, 0};
  c.bias = -8.0;
  c.threshold = 0.5;
  m.combiners.push_back(c);
  m.default_terms = c.terms;
  return m;
}

}  // namespace rgbd::whitened_test

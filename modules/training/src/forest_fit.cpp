#include "rgbd/training/forest_fit.hpp"

#include <algorithm>
#include <stdexcept>

namespace rgbd::training {

namespace w = rgbd::whitened;

whitened::SegmentDescription describeSample(const SegmentSample& s) {
  w::SegmentDescription d = s.segment;
  d.z = s.hog;
  d.margin = s.margin;
  return d;
}

namespace {

/// The forest of the samples selected by `use` (their rows of `inputs`), with class-balancing weights.
w::SegmentForest grow(const std::vector<SegmentSample>& samples, const cv::Mat& inputs, const std::vector<bool>& use,
                      const w::ForestOptions& options) {
  int pos = 0, neg = 0;
  for (size_t i = 0; i < samples.size(); ++i)
    if (use[i]) pos += samples[i].positive, neg += samples[i].negative;
  if (pos == 0 || neg == 0) throw std::invalid_argument("fitForest: a fold has no bag or no other segment");
  cv::Mat x(pos + neg, inputs.cols, CV_32F), y(pos + neg, 1, CV_32F), wt(pos + neg, 1, CV_32F);
  int r = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!use[i] || !(samples[i].positive || samples[i].negative)) continue;
    inputs.row(static_cast<int>(i)).copyTo(x.row(r));
    y.at<float>(r) = samples[i].positive ? 1.0f : 0.0f;
    wt.at<float>(r) = samples[i].positive ? static_cast<float>(neg) / pos : 1.0f;
    ++r;
  }
  return w::SegmentForest::train(x, y, wt, options);
}

}  // namespace

ForestFit fitForest(int terms, const std::vector<SegmentSample>& samples, const std::vector<FrameInfo>& frames,
                    const ForestFitOptions& options) {
  if (options.folds < 2) throw std::invalid_argument("fitForest: folds must be >= 2");
  // Folds by scene: group g goes to fold (rank of g) % folds.
  std::vector<int> groups;
  for (const FrameInfo& f : frames) groups.push_back(f.group);
  std::sort(groups.begin(), groups.end());
  groups.erase(std::unique(groups.begin(), groups.end()), groups.end());
  if (static_cast<int>(groups.size()) < options.folds)
    throw std::invalid_argument("fitForest: " + std::to_string(groups.size()) + " scenes, fewer than " +
                                std::to_string(options.folds) + " folds");
  auto foldOf = [&](int frame) {
    return static_cast<int>(std::lower_bound(groups.begin(), groups.end(), frames[frame].group) - groups.begin()) %
           options.folds;
  };
  // Every sample's input once: the folds and the final forest take their rows.
  const int n_inputs = static_cast<int>(w::forestInput(terms, {}).size());
  cv::Mat inputs(static_cast<int>(samples.size()), n_inputs, CV_32F);
  for (size_t i = 0; i < samples.size(); ++i) {
    const std::vector<float> in = w::forestInput(terms, describeSample(samples[i]));
    std::copy(in.begin(), in.end(), inputs.ptr<float>(static_cast<int>(i)));
  }
  ForestFit out;
  out.held_out.assign(samples.size(), 0.0);
  // First pass: per fold, a forest without it predicts it.
  for (int k = 0; k < options.folds; ++k) {
    std::vector<bool> use(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) use[i] = foldOf(samples[i].frame) != k;
    const w::SegmentForest f = grow(samples, inputs, use, options.forest);
    for (size_t i = 0; i < samples.size(); ++i)
      if (!use[i]) {
        const float* row = inputs.ptr<float>(static_cast<int>(i));
        out.held_out[i] = w::forestLogit(f.predict(std::vector<float>(row, row + n_inputs)));
      }
  }
  // Second pass: the forest of the model, on everything.
  out.forest = grow(samples, inputs, std::vector<bool>(samples.size(), true), options.forest);
  return out;
}

}  // namespace rgbd::training

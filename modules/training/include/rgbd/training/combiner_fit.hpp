#pragma once
// Fitting the whitened-hog combiners (whitened.hpp's Combiner) to calibration segments:
// the per-frame threshold objective, the search of the combination's direction, logistic
// regression and the shape term's Gaussian ratios. No I/O; used by Trainer (trainer.hpp).
#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/hog_detector/whitened.hpp"

namespace rgbd::training {

/// One scored segment of a calibration frame.
struct SegmentSample {
  int frame = 0;
  bool positive = false, negative = false;  ///< for the terms; neither = ambiguous (partly a bag)
  bool window_in_label = false;             ///< the Table 1 criterion for the hypothesis window
  cv::Rect box;                             ///< the window
  double hog = 0, shape = 0, colour = 0, margin = 0;
  std::array<double, 4> shape_features{};
  std::vector<int> hist;
  /// What the forest combiner sees of the segment (whitened::describe at calibration; its z and
  /// margin are taken from `hog` and `margin` above, which the third pass may update).
  whitened::SegmentDescription segment;
  /// dnn-detector's evidence of the segment, when its frame came with it and the network looked at
  /// it: the class scores' log-odds in `net` (its `embedding` is the embedding model's cross-fitted
  /// logit, set by the trainer's fourth pass) and the embedding itself.
  bool has_evidence = false;
  whitened::NetworkFeatures net;
  std::vector<float> embedding;
};

struct FrameInfo {
  bool labelled = false;
  bool real = false;  ///< a real (or composite) frame, not a generated one
  int group = 0;      ///< frames of one scene share a group (held-out folds keep a group together)
  bool evidence = false;  ///< the frame came with the network's evidence
  std::string photo;      ///< the real photo of its object ("" = none known)
  int photo_fold = -1;  ///< Trainer's photo_folds: the fold of the frame's photo (-1 = none)
};

/// How a threshold is chosen over the frames' best hypotheses.
struct ThresholdObjective {
  double fp_weight = 1.0;     ///< objective = correct - fp_weight x false positives ...
  double max_fp_rate = -1;    ///< ... unless >= 0: the most correct within this many fp per bag-less frame
  /// Frames are weighted: a real frame counts this many generated ones (1 = all alike).
  double real_weight = 1.0;
  /// >= 0: the objective counts the real frames alone (correct - fp_weight x false positives), and
  /// a threshold is admissible only while the generated frames without a bag have at most this many
  /// false positives per frame (generated frames then only break ties).
  double generated_fp_cap = -1;
};

/// A threshold on the frames' best hypotheses and what it gives on the calibration frames.
struct ThresholdChoice {
  double objective = -1e18;
  double threshold = 1.0;  ///< on p
  int correct = 0, fp = 0, fp_bagless = 0;
};

/// The threshold for combiner `c` over each frame's best hypothesis (what Table 1 scores),
/// compared as logits (p saturates near 1). Ties keep the lower threshold.
ThresholdChoice chooseThreshold(const whitened::Combiner& c, const std::vector<SegmentSample>& samples,
                                const std::vector<FrameInfo>& frames, const ThresholdObjective& objective);
/// The same over given per-sample logits (e.g. a forest's held-out predictions).
ThresholdChoice chooseThreshold(const std::vector<double>& logits, const std::vector<SegmentSample>& samples,
                                const std::vector<FrameInfo>& frames, const ThresholdObjective& objective);

/// A combination z + shape x S + colour x C + margin x m and its frame objective.
struct Direction {
  double shape = 0, colour = 0, margin = 0;
  double objective = -1e18, smoothed = -1e18;
};

/// Every grid point's threshold objective on the frames; the winner has the best mean
/// objective over its 3x3x3 neighbourhood (ties: the first, smallest weights).
Direction chooseDirection(const std::vector<double>& ws, const std::vector<double>& wc, const std::vector<double>& wm,
                          const std::vector<SegmentSample>& samples, const std::vector<FrameInfo>& frames,
                          const ThresholdObjective& objective);

/// from, from + step, ... up to `to` (inclusive, within 1e-9).
std::vector<double> grid(double from, double to, double step);

/// Class-balanced logistic regression by Newton's method: minimises the class-weighted log loss
/// (each class weighs n / 2 in all) + ridge / 2 |weights|^2 (the bias unpenalised):
/// beta = (bias, weights of x's columns).
void fitLogistic(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, Eigen::VectorXd& beta, double ridge = 1e-2);

/// Gaussian ratio of a feature's finite values (sd floored at 0.05, clamp 5).
whitened::GaussianRatio fitRatio(const std::string& name, const std::vector<double>& pos,
                                 const std::vector<double>& neg);

/// Per sample, its z against the best z of its frame's other windows (whitened::frameMargins);
/// samples of one frame must be consecutive.
void setFrameMargins(std::vector<SegmentSample>& samples);

}  // namespace rgbd::training

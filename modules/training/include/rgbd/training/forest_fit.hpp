#pragma once
// Growing the forest combiner (rgbd/hog_detector/segment_forest.hpp) on calibration segments,
// and its held-out predictions for the threshold: a forest scores the segments it was grown on
// far better than new ones, so the threshold is chosen on predictions of forests that did not see
// the scene (k folds, a scene's frames in one fold). No I/O; used by Trainer (trainer.hpp).
#include <vector>

#include "rgbd/hog_detector/segment_forest.hpp"
#include "rgbd/training/combiner_fit.hpp"

namespace rgbd::training {

struct ForestFitOptions {
  whitened::ForestOptions forest;
  int folds = 5;  ///< held-out folds for the threshold (>= 2)
};

struct ForestFit {
  whitened::SegmentForest forest;  ///< grown on every positive and negative sample
  std::vector<double> held_out;    ///< per sample: the logit of the forest of the folds without its scene
};

/// The description of a calibration sample (as whitened::describe gives the scorer).
whitened::SegmentDescription describeSample(const SegmentSample& s);

/// Grows the forest of term subset `terms` on the samples that are positive or negative (the
/// positives weighted so that both classes weigh alike), and the held-out logits of every sample.
/// Throws std::invalid_argument with fewer groups than folds or without both classes.
ForestFit fitForest(int terms, const std::vector<SegmentSample>& samples, const std::vector<FrameInfo>& frames,
                    const ForestFitOptions& options);

}  // namespace rgbd::training

#pragma once
// The forest combiner of whitened-hog: a regression forest (OpenCV's cv::ml::RTrees, Breiman's
// random forest) that maps what is known of a segment -- its best template z and margin, its
// physical shape, its mean colour -- to the probability that it is the object.
// Why a forest: on real frames the terms are not independent evidence (a dark, bag-sized segment
// high above the floor is a monitor; the same at the floor is a bag), and a sum of log-likelihood
// ratios cannot say so. Trained on calibration segments by rgbd::training::Trainer.
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <array>
#include <string>
#include <vector>

#include "rgbd/segmentation.hpp"

namespace rgbd::whitened {

/// What the forest sees of one segment.
struct SegmentDescription {
  double z = 0;                      ///< best template z (whitened::SegmentScore::hog)
  double margin = 0;                 ///< z minus the best z of the frame's other segments
  std::array<double, 4> shape{};     ///< shapeFeatures(): log extents (m), support height (m; NaN = no plane)
  int points = 0;                    ///< points of the segment
  double depth_m = 0;                ///< centroid distance along the optical axis
  double radius_m = 0;               ///< centroid to farthest point
  cv::Vec3f lab{0, 0, 0};            ///< mean CIE L*a*b*
  double aspect = 1;                 ///< box width / height (pixels)
};

/// The forest's input for a term subset (bits of whitened::Term), in this order:
/// hog: z, margin; shape: log extent 0, 1, 2, support height (-1 when none), has a support plane
/// (0/1), log points, depth, log radius, log aspect; colour: L*, a*, b*.
std::vector<float> forestInput(int terms, const SegmentDescription& d);

/// How a forest is grown.
struct ForestOptions {
  int trees = 50;          ///< number of trees
  int max_depth = 10;      ///< deepest split
  int min_leaf = 10;       ///< fewest (weighted) samples to split a node
};

class SegmentForest {
 public:
  SegmentForest() = default;
  /// Grows a forest on rows of `x` (CV_32F, one sample a row) with targets `y` (CV_32F, 0 or 1)
  /// and per-sample weights `w` (CV_32F). Deterministic. Throws std::invalid_argument on empty
  /// or mismatched input.
  static SegmentForest train(const cv::Mat& x, const cv::Mat& y, const cv::Mat& w, const ForestOptions& options);
  bool empty() const { return trees_.empty(); }
  /// Number of inputs it was grown on.
  int inputs() const { return inputs_; }
  /// The mean of the trees' leaves, clamped to [0, 1]; throws std::invalid_argument on a wrong input size.
  double predict(const std::vector<float>& input) const;
  /// OpenCV's own (YAML) text of the forest, kept inside the model's JSON.
  std::string toText() const;
  /// Throws std::runtime_error naming `file` when the text is not a forest of `inputs` inputs.
  static SegmentForest fromText(const std::string& text, int inputs, const std::string& file);

 private:
  cv::Ptr<cv::ml::RTrees> trees_;
  int inputs_ = 0;
};

}  // namespace rgbd::whitened

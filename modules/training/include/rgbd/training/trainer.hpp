#pragma once
// Learning the whitened-hog model (rgbd/hog_detector/whitened.hpp) in three passes, from
// any mix of generated scenes, real frames, composites of real objects in real frames, and
// photos; rgbd-train-detector is the command line on top of it (sources.hpp feeds it).
//   first pass:  background frames give the HOG block mean and stationary autocovariance;
//                labelled boxes give positive windows (generated and real kept apart);
//   templates:   LDA templates w = (Sigma + lambda I)^-1 (mu_pos - mu_bg), mu_pos the k-means
//                centres of each pool of positives, plus one per photo; or (hog_term "logistic")
//                one template learned against the windows of real segments that are not the
//                object (addNegatives): real clutter, not the average background window;
//   second pass: calibration frames, segmented as the pipeline does, labelled by their boxes,
//                give every segment's HOG term, shape features and colour histogram; with
//                photo_folds, a frame whose object comes from a real photo is scored by templates
//                built without that photo's positives (cross-fitting; the shape and colour
//                ratios likewise in the third pass);
//   third pass:  the shape and colour terms, then one combiner and threshold per subset of
//                terms, chosen on each frame's best hypothesis (what Table 1 scores).
// Deterministic: the same calls in the same order give the same model.
#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rgbd/frame_codec.hpp"
#include "rgbd/hog_detector/prototype.hpp"
#include "rgbd/hog_detector/whitened.hpp"
#include "rgbd/network_evidence.hpp"
#include "rgbd/segmentation.hpp"
#include "rgbd/training/combiner_fit.hpp"
#include "rgbd/training/forest_fit.hpp"

namespace rgbd::training {

struct TrainerOptions {
  int window_cells = 8;                       ///< canonical window side, 8-px cells
  int margin_cells = 1;                       ///< cells around a box in which the window slides
  std::vector<double> box_scales{1.0, 1.25};  ///< box sizes searched, in windows
  double blur_sigma = 1.2;                    ///< pixels of the canonical window (0 = none)
  double lambda_factor = 0.01;                ///< lambda = this x the mean variance of a HOG value
  int clusters = 6;                           ///< templates from the generated positives (k-means)
  int real_clusters = 4;                      ///< templates from the real positives (k-means; 0 = none)
  int min_label_side = 16;                    ///< thinner labelled boxes (pixels) are not positives
  int min_segment_side = 12;                  ///< as hog-detector's --whitened-min-side
  /// Segments of fewer cloud points are neither negatives nor scored (stored in the model). 100: the
  /// segmenter's min_points before it kept small parts (40) for mOSD; the detector was tuned on it.
  int min_segment_points = 100;
  double margin_weight = -1;                  ///< < 0: searched 0..2 with the direction
  /// The direction search's range of the shape and colour weights per unit of z (12 steps each).
  double direction_shape_max = 3.0, direction_colour_max = 6.0;
  /// Extra weight of colour pixels from photo masks (addColourExamples) against segment pixels.
  double photo_colour_weight = 1.0;
  ThresholdObjective objective;
  /// The HOG term's templates: "lda" (k-means centres of the positives, whitened by the background
  /// statistics) or "logistic" (one template: a class-balanced logistic regression of every positive
  /// window against the negative windows of addNegatives(), ridge hog_ridge on the weights; its z is
  /// in standard deviations of those negatives, their mean at 0).
  std::string hog_term = "lda";
  double hog_ridge = 100.0;
  /// The combiner: "logistic" (the weighted sum of the terms) or "forest" (segment_forest.hpp;
  /// its threshold on held-out predictions by scene).
  std::string combiner = "logistic";
  ForestFitOptions forest;
  /// > 0 (LDA only): the calibration's terms are cross-fitted by photo. The photos of the tagged real
  /// positives are dealt, in name order, into this many folds; a calibration frame whose object comes
  /// from a photo of fold f is scored by the model's templates with the real clusters rebuilt without
  /// fold f's positives, by shape ratios without fold f's bag segments, and by a colour ratio without
  /// fold f's bag pixels (its photos' masks and its frames' bag segments). At run time every object
  /// is from a photo the model never saw, and the calibration's own photos score higher than those
  /// (the threshold comes out too high: docs/RESULTS.md, session 17). 0 = off: the model's own terms.
  int photo_folds = 0;
  /// The network's terms (issue #32), when the calibration frames come with dnn-detector's evidence:
  /// how it was made (EvidenceExtractor::features(), "" = no network term), the ridge of the
  /// embedding's logistic model (on standardised values) and its cross-fitting folds (K x K: by
  /// scene and by photo, so that a segment's embedding logit comes from a model that saw neither).
  std::string network_features;
  double network_ridge = 300;
  int network_folds = 5;
  /// The terms that decide by default (Model::default_terms): "auto" = all, the network's too when
  /// there is a network term.
  std::string default_terms = "auto";
};

/// Counts of what the trainer has seen (they go into the model's `training` record).
struct TrainerCounts {
  int background_frames = 0;
  int generated_positives = 0, real_positives = 0;
  int calib_frames = 0, calib_bagless = 0, calib_real_frames = 0, calib_real_bagless = 0;
  int bag_segments = 0, other_segments = 0;
  int64_t photo_colour_pixels = 0;
  int calib_cross_fitted = 0;  ///< photo_folds: calibration frames scored without their photo's positives
  int calib_evidence_frames = 0, evidence_segments = 0;  ///< calibration frames and segments with the network's evidence
};

class Trainer {
 public:
  /// Throws std::invalid_argument on a window or margin outside what the model supports.
  explicit Trainer(TrainerOptions options);

  // ---- first pass
  /// Background statistics of a whole frame (RGB) and of its half-size copy (larger objects).
  void addBackground(const cv::Mat& color);
  /// Positive windows of labelled boxes of a frame (RGB); boxes thinner than min_label_side are skipped.
  /// `flip`: also the mirrored window of each box. `photo`: the real photo the object was cut from
  /// ("" = none known), for photo_folds.
  void addPositives(const cv::Mat& color, const std::vector<cv::Rect>& boxes, bool real, bool flip = false,
                    const std::string& photo = {});
  /// One template from a photo (the whole image is the object), after the clustered ones.
  void addPhotoTemplate(const Prototype& photo, const std::string& name);
  /// Negative windows (hog_term "logistic"): the box of every segment of a real frame that is not
  /// the object (its box centre outside every label and IoU < 0.1 with each, as the calibration's
  /// negatives), at box scale 1.
  void addNegatives(const cv::Mat& color, const Segmentation& segmentation, const std::vector<cv::Rect>& labels);
  int negatives() const { return static_cast<int>(negative_windows_.size()); }

  // ---- templates; needs the first pass. Throws std::runtime_error when a pool is too small.
  void buildTemplates();

  // ---- second pass; needs buildTemplates()
  /// `scene`: frames of one scene (a sequence folder, a generated room) share it, so that the
  /// forest's held-out folds keep them together; empty = a scene of its own. `photo`: the real photo
  /// of the frame's object ("" = none known); with photo_folds, the frame is scored without it.
  /// `evidence`: dnn-detector's for the frame (nullptr = none; its features must be
  /// options.network_features).
  void addCalibrationFrame(const cv::Mat& color, const Segmentation& segmentation, const std::vector<cv::Rect>& labels,
                           bool real, const std::string& scene = {}, const std::string& photo = {},
                           const NetworkEvidence* evidence = nullptr);
  /// Pixels of a photo's object (mask != 0) as extra bag colour (RGB image); `photo` as for addPositives.
  void addColourExamples(const cv::Mat& color, const cv::Mat& mask, const std::string& photo = {});

  /// Every calibration segment's raw terms as CSV (frame, labels, z, shape features, window, the
  /// colour-bin counts); throws std::runtime_error naming the file when it cannot write.
  void writeSamples(const std::string& path) const;

  // ---- third pass: the model, with `record` (how it was made) plus the counts as its training record.
  whitened::Model finish(nlohmann::json record);

  const TrainerCounts& counts() const { return counts_; }
  /// The model so far (after buildTemplates(): its templates, and a HOG-only combiner).
  const whitened::Model& model() const { return model_; }
  /// Calibration frames added so far.
  int calibrationFrames() const { return static_cast<int>(frames_.size()); }
  /// Calibration segments scored so far (their terms are filled in by finish()).
  const std::vector<SegmentSample>& samples() const { return samples_; }
  /// photo_folds: the fold of each photo of the real positives (after buildTemplates()).
  const std::map<std::string, int>& photoFolds() const { return photo_fold_; }

 private:
  void fitTerms();
  /// Fourth pass: the embedding's model (cross-fitted for the calibration) and the combiners with
  /// the network's terms; nothing without evidence.
  void fitNetworkTerm(nlohmann::json& subsets);
  std::vector<double> crossFittedEmbeddingLogits() const;
  whitened::Combiner fitNetworkCombiner(int terms, nlohmann::json& subsets) const;
  void fitCombiners(nlohmann::json& subsets);
  whitened::Combiner fitCombiner(int terms, nlohmann::json& subsets) const;
  /// The combiner with its threshold and calibration figures (also logged and added to `subsets`).
  whitened::Combiner withThreshold(whitened::Combiner cb, const ThresholdChoice& best, nlohmann::json& subsets) const;
  whitened::Template makeTemplate(const std::string& name, const Eigen::VectorXd& mu_pos, int examples) const;
  /// k-means templates of the real (or generated) positives whose index passes `keep`.
  std::vector<whitened::Template> clusteredTemplates(bool real, int clusters,
                                                     const std::function<bool(size_t)>& keep) const;
  void buildPhotoFolds(size_t first_real_template);
  void addLogisticTemplate();

  TrainerOptions options_;
  whitened::Model model_;
  hog::HogExtractor extractor_;
  whitened::BackgroundStats background_;
  // first pass
  std::vector<Eigen::VectorXf> generated_pos_, real_pos_;
  std::vector<double> generated_aspect_, generated_light_, real_aspect_, real_light_;
  std::vector<std::string> real_photo_;  ///< per real positive: its photo ("" = none known)
  std::vector<std::pair<std::string, Eigen::VectorXf>> photo_templates_;
  std::vector<Eigen::VectorXf> negative_windows_;
  // templates
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd mu_bg_;
  bool templates_built_ = false;
  std::unique_ptr<whitened::Scorer> hog_only_;  ///< the second pass scores segments by the HOG term alone
  std::map<std::string, int> photo_fold_;       ///< photo_folds: photo -> fold
  std::vector<std::unique_ptr<whitened::Scorer>> fold_hog_only_;  ///< photo_folds: per fold, without its photos
  // second pass
  std::vector<SegmentSample> samples_;
  std::vector<FrameInfo> frames_;
  std::vector<std::string> scenes_;  ///< FrameInfo::group indexes this
  std::map<std::string, std::vector<double>> photo_colour_of_;  ///< per photo ("" = untagged), its masks' colour bins
  TrainerCounts counts_;
};

/// A segment box that is not the object: its centre outside every label and IoU < 0.1 with each.
bool isNegative(const cv::Rect& box, const std::vector<cv::Rect>& labels);

/// log P(bin | bag) - log P(bin | other) from Laplace-smoothed (+1) bin counts.
std::vector<double> colourLogRatio(const std::vector<double>& bag_counts, const std::vector<double>& other_counts);

}  // namespace rgbd::training

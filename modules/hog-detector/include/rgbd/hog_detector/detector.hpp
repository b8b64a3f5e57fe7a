#pragma once
// The detector of report section 3.4: prototypes' HOG compared with windows of
// the segment images by histogram intersection, weighted by a size prior.
//
// Window schemes (DetectionMethod), any subset on the same frame:
//  - target scaling: the largest part of the segment's box with the prototype's
//    aspect ratio, centred, is resized to the prototype's size; one comparison.
//  - single-scale: the prototype (scale 1) slides over the segment's box.
//  - multi-scale: the prototype scaled min_scale..max_scale slides over the box.
//  - image-only: multi-scale over the whole image, no segments, no size prior.
// Sliding windows use one block grid of the whole frame (computed once per
// frame) and move in cell steps (8 px) on it; a segment's box is searched by
// the windows that lie inside it.
//
// A segment box smaller than the window (in width or height), SmallSegment:
//  - kCentre (default): the window is placed once in that dimension, centred on
//    the box (snapped to the cell grid, clamped to the frame), so it sees the
//    segment and its surroundings;
//  - kSkip: that window size is not scored for the segment (counted in
//    DetectorStats::windows_not_fitting); a segment no window fits gets no
//    hypothesis from the method.
// A window larger than the frame is skipped (DetectorStats::windows_too_large).
// Target scaling always fits (it resizes the segment image).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "rgbd/frame_codec.hpp"
#include "rgbd/hog_detector/hog.hpp"
#include "rgbd/hog_detector/prototype.hpp"
#include "rgbd/hog_detector/whitened.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/segmentation.hpp"

namespace rgbd {

/// Parses a name of methodName; throws std::invalid_argument listing the names.
DetectionMethod parseMethod(const std::string& name);
/// The report's four, in its Table 1 order (whitened-hog, not in the report, is not among them).
std::vector<DetectionMethod> allMethods();
/// The model file whitened-hog loads by default: $RGBD_DEFAULT_MODEL, else the one the
/// build trains from the generated scenes (build/share/rgbd/whitened_hog_model.json).
std::string defaultModelPath();

enum class SmallSegment { kCentre, kSkip };

struct DetectorParams {
  /// The first one decides DetectionList::best: whitened-hog (issue #8; it beats the report's
  /// methods on every measure, hog-detector README), then the report's four.
  std::vector<DetectionMethod> methods = {DetectionMethod::kWhitenedHog, DetectionMethod::kMultiScale,
                                          DetectionMethod::kSingleScale, DetectionMethod::kTargetScaling,
                                          DetectionMethod::kImageOnly};
  hog::HogParams hog;
  /// Prototypes are resized so that their longer side is this many pixels (0 = as given);
  /// the report's prototype was 300x300.
  int prototype_max_side = 300;
  double min_scale = 0.4;    ///< multi-scale: smallest prototype scale
  double max_scale = 1.0;    ///< largest
  double scale_step = 0.1;
  bool size_prior = true;    ///< weight segment scores by a Gaussian of the segment radius
  double size_prior_mean_m = 0.15;  ///< metres
  double size_prior_sd_m = 0.10;    ///< metres
  int min_segment_side_px = 8;      ///< segments whose (clipped) box is thinner are skipped
  SmallSegment small_segment = SmallSegment::kCentre;  ///< a segment box smaller than the window (see above)
  double nms_iou = 0.5;             ///< hypotheses of a method overlapping a better one by more are suppressed
  int max_detections_per_method = 50;  ///< after NMS, the best ones kept
  // whitened-hog (whitened.hpp): a model file written by rgbd-train-detector.
  std::string whitened_model;          ///< "" = defaultModelPath()
  /// Which terms score (each subset has its own learned combiner); kAutoTerms: the model's default_terms.
  int whitened_terms = whitened::kAutoTerms;
  double whitened_threshold = -1;      ///< on the combined probability; < 0 = the model's learned one
  int whitened_min_side_px = 12;       ///< segment boxes thinner than this are not scored
};

/// exp(-(r - mean)^2 / (2 sd^2)), in (0, 1]; 1 at the mean.
float sizePriorWeight(double radius_m, double mean_m, double sd_m);

/// Intersection over union of two boxes.
double iou(const cv::Rect& a, const cv::Rect& b);

/// Greedy non-maximum suppression: best score first (ties: earlier first), drop
/// boxes overlapping a kept one by more than `iou_threshold`, keep at most `max_keep`.
std::vector<Detection> nonMaximumSuppression(std::vector<Detection> hypotheses, double iou_threshold, int max_keep);

/// Index of the highest-scoring detection of `method` in `list` (-1 when none).
int bestOf(const DetectionList& list, DetectionMethod method);

/// What the detector skipped (cumulative over detect() calls).
struct DetectorStats {
  int64_t frames = 0;
  int64_t hypotheses = 0;              ///< scored segment/method pairs plus image-only windows
  int64_t segments_outside = 0;        ///< box empty after clipping to the image
  int64_t segments_too_small = 0;      ///< box thinner than min_segment_side_px
  int64_t windows_too_large = 0;       ///< a prototype scale larger than the frame
  int64_t windows_not_fitting = 0;     ///< SmallSegment::kSkip: a window larger than the segment box
  int64_t frames_with_evidence = 0;    ///< frames whose network evidence the model scored
};

class HogDetector {
 public:
  /// Throws std::invalid_argument on bad parameters (no methods, scales, sd <= 0).
  explicit HogDetector(DetectorParams params = {});

  /// Replaces the whitened-hog model (the constructor loads params.whitened_model when
  /// whitened-hog is among the methods); throws std::invalid_argument when it lacks the terms.
  void setModel(const whitened::Model& model);
  /// The whitened-hog scorer (nullptr when the method is off and no model was set).
  const whitened::Scorer* scorer() const { return scorer_.get(); }
  /// The threshold whitened-hog applies (params, else the model's).
  double whitenedThreshold() const;

  /// Prepares the prototypes' descriptors at every scale; throws std::runtime_error
  /// naming the prototype when one is unusable (see prototypeProblem). At least one.
  void setPrototypes(const std::vector<Prototype>& prototypes);
  size_t prototypeCount() const { return prototypes_.size(); }

  /// Runs every configured method. `color` is the frame's CV_8UC3 image; segments'
  /// boxes are on its pixel grid. Deterministic: the same inputs give the same list.
  /// `evidence`: dnn-detector's for the same frame (nullptr = none): with a model that has network
  /// terms (whitened_terms), the segments it covers are scored with them.
  DetectionList detect(const cv::Mat& color, const Segmentation& segmentation, const NetworkEvidence* evidence = nullptr);
  DetectionList detect(const RgbdFrame& frame, const Segmentation& segmentation,
                       const NetworkEvidence* evidence = nullptr);

  const DetectorParams& params() const { return params_; }
  const DetectorStats& stats() const { return stats_; }

 private:
  struct ScaledPrototype {
    double scale = 1.0;
    cv::Size size;            // pixels, multiple of 8
    hog::BlockGrid grid;
    double sum = 0.0;
    bool usable = false;      // larger than one block
  };
  struct PreparedPrototype {
    Prototype source;         // resized to prototype_max_side
    std::vector<ScaledPrototype> scaled;  // per scales_ entry
    ScaledPrototype unit;     // scale 1 (single-scale, target scaling)
  };
  ScaledPrototype prepare(const Prototype& p, double scale) const;
  /// Intersection of sp's window at cell (cx, cy) of the frame grid, computed once per
  /// frame: overlapping segments and the schemes of one frame share the scores.
  float windowScore(const hog::BlockGrid& grid, const ScaledPrototype& sp, int cx, int cy);
  std::vector<Detection> hypothesesImpl(DetectionMethod method, const cv::Mat& color, const hog::BlockGrid& grid,
                                        const Segmentation& segmentation, const NetworkEvidence* evidence);
  enum class Slid { kScored, kTooLarge, kDoesNotFit };
  /// Best window of sp inside region (see the header comment) into best.
  Slid slide(const hog::BlockGrid& grid, const cv::Rect& region, const ScaledPrototype& sp, Detection& best);
  void slideAll(const hog::BlockGrid& grid, const ScaledPrototype& sp, int prototype, std::vector<Detection>& out);

  DetectorParams params_;
  hog::HogExtractor extractor_;
  std::vector<double> scales_;
  std::vector<PreparedPrototype> prototypes_;
  DetectorStats stats_;
  std::map<const ScaledPrototype*, std::vector<float>> score_cache_;  // per frame; NaN = not yet computed
  std::unique_ptr<whitened::Scorer> scorer_;
  std::vector<Detection> whitenedHypotheses(const cv::Mat& color, const Segmentation& segmentation,
                                            const NetworkEvidence* evidence);
};

}  // namespace rgbd

#pragma once
// A model checked as hog-detector runs it (HogDetector, NMS, threshold) on labelled sequence
// folders: the found fraction, the false positives per frame without the object, and the
// detection CPU time. rgbd-train-detector --evaluate and rgbd-teach's check.
#include <string>
#include <vector>

#include "rgbd/pipeline/frame_segmenter.hpp"

namespace rgbd::training {

struct EvaluationOptions {
  std::string terms = "auto";              ///< as hog-detector --whitened-terms
  double threshold = -1;                   ///< < 0: the model's
  int min_side_px = 0;                     ///< as hog-detector --whitened-min-side
  bool per_frame = false;                  ///< also print each frame's best hypothesis and the best on the object
  /// With network terms: the network ("" = dnn-detector's YAML's, else the build's; "off" = none) and
  /// dnn-detector's YAML ("" = config/dnn-detector.yaml); the evidence is made as the node makes it.
  std::string network, dnn_config;
};

struct EvaluationTotals {
  int labelled = 0;     ///< frames with the object
  int found = 0;        ///< of them, frames whose best detection's centre is inside a label
  int bagless = 0;      ///< frames without it
  int fp_bagless = 0;   ///< of them, frames with a detection
  int fp = 0;           ///< detections outside every label, all frames
  int frames = 0;
  double cpu_ms = 0;    ///< detection only (not segmentation), all frames
  double network_ms = 0;  ///< the network's evidence, all frames (0 without network terms)
  double threshold = 0; ///< the threshold used
  double foundFraction() const { return labelled ? double(found) / labelled : 0.0; }
  double falsePositivesPerEmptyFrame() const { return bagless ? double(fp_bagless) / bagless : 0.0; }
};

/// Prints a markdown table (one row per folder, then "all") and the time line to stdout.
/// Throws std::invalid_argument without folders, std::runtime_error on an unreadable model or folder.
EvaluationTotals evaluateModel(const std::string& model_path, const std::vector<std::string>& dirs,
                               const FrameSegmenterParams& segmenter_params, const EvaluationOptions& options);

}  // namespace rgbd::training

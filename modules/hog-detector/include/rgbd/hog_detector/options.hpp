#pragma once
// The detector's command-line options, shared by the hog-detector node and rgbd-eval.
#include <string>
#include <vector>

#include "rgbd/hog_detector/detector.hpp"

namespace CLI {
class App;
}

namespace rgbd {

struct DetectorOptions {
  std::vector<std::string> prototypes;  ///< image paths
  std::vector<std::string> methods = {"whitened-hog", "multi-scale", "single-scale", "target-scaling", "image-only"};
  std::string whitened_terms = "auto";  ///< the model's default_terms
  std::string hog_weighting = "opencv";  ///< opencv | cell-shared
  std::string small_segment = "centre";  ///< centre | skip
  DetectorParams params;
  /// The parameters with methods and weighting parsed; throws std::invalid_argument.
  DetectorParams resolve() const;
  /// Loads the prototypes; throws std::runtime_error with a one-line reason
  /// (none given, missing, unreadable, too small).
  std::vector<Prototype> loadPrototypes() const;
};

/// --prototype (repeatable), --methods, --hog-weighting, --prototype-max-side, --min-scale,
/// --max-scale, --scale-step, --size-prior/--no-size-prior, --size-prior-mean, --size-prior-sd,
/// --nms-iou, --max-detections; whitened-hog: --model, --whitened-terms, --whitened-threshold, --whitened-min-side.
void addDetectorOptions(CLI::App& app, DetectorOptions& options);

}  // namespace rgbd

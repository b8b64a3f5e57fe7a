#pragma once
// Detections as plain values (no LCM), shared by the detector, the viewer and
// the evaluators; converted to and from rgbd::detection_list_t here.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rgbd {

class detection_list_t;

/// Detection methods; the values are detection_t::METHOD_*.
enum class DetectionMethod : int8_t {
  kImageOnly = 0,
  kMultiScale = 1,
  kSingleScale = 2,
  kTargetScaling = 3,
  kWhitenedHog = 4,  ///< not in the report: whitened HOG + shape + colour per segment (hog-detector README)
};

/// "image-only", "multi-scale", "single-scale", "target-scaling", "whitened-hog": the names of Table 1
/// and of every --methods option; "method-N" for a value this build does not know.
std::string methodName(DetectionMethod method);

/// One scored hypothesis (see lcmtypes/detection_t.lcm).
struct Detection {
  int segment_id = 0;  ///< 0 for image-only
  DetectionMethod method = DetectionMethod::kMultiScale;
  float score = 0.0f;
  float raw_score = 0.0f;
  float weight = 1.0f;
  int template_index = 0;
  float template_scale = 1.0f;
  cv::Rect box;  ///< frame pixels
  Eigen::Vector3f centroid = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  cv::Point2f center() const { return {box.x + box.width * 0.5f, box.y + box.height * 0.5f}; }
};

struct DetectionList {
  int64_t utime = 0;
  int64_t seq = 0;
  std::vector<Detection> detections;
  int best = -1;  ///< index of the best detection, -1 = none
};

detection_list_t toMessage(const DetectionList& detections);
DetectionList fromMessage(const detection_list_t& msg);

}  // namespace rgbd

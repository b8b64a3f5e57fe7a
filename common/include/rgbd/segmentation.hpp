#pragma once
// Segments and detections as plain values (no LCM), shared by the segmenter,
// the detector, the viewer and the evaluators; converted to and from the
// rgbd::segment_list_t / rgbd::detection_list_t messages here.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rgbd {

class segment_list_t;
class detection_list_t;

/// One connected component of the cloud (see lcmtypes/segment_t.lcm for units).
struct Segment {
  int id = 0;                                       ///< >= 1, its value in the label image
  int num_points = 0;
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();  ///< metres, camera optical frame
  float radius = 0.0f;                              ///< metres, max distance centroid -> point
  Eigen::Vector3f extent = Eigen::Vector3f::Zero(); ///< metres along principal axes, largest first
  float support_height = std::numeric_limits<float>::quiet_NaN();  ///< metres above its support plane
  cv::Rect bbox;                                    ///< frame pixels
  cv::Vec3f mean_lab{0, 0, 0};                      ///< CIE L*a*b*
};

/// The segments of one frame and their label image (CV_16UC1 on the frame grid
/// subsampled by label_step; value = Segment::id, 0 = none).
struct Segmentation {
  int64_t utime = 0;
  int64_t seq = 0;
  int frame_width = 0;
  int frame_height = 0;
  bool paper_mode = false;
  std::vector<Segment> segments;
  cv::Mat labels;
  int label_step = 1;
};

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
  float hog_score = 0.0f;
  float size_weight = 1.0f;
  int prototype = 0;
  float prototype_scale = 1.0f;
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

/// label zlib level: 1 is fast and shrinks a label image ~50x; < 0 sends it raw.
segment_list_t toMessage(const Segmentation& segmentation, int label_zlib_level = 1);
/// Throws CodecError when the (validated) message's label image does not decode.
Segmentation fromMessage(const segment_list_t& msg);

detection_list_t toMessage(const DetectionList& detections);
DetectionList fromMessage(const detection_list_t& msg);

}  // namespace rgbd

#pragma once
// Segments as plain values (no LCM), shared by the segmenter, the detector,
// the viewer and the evaluators; converted to and from rgbd::segment_list_t
// here. Detections: rgbd/detection.hpp.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rgbd {

class segment_list_t;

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

/// label zlib level: 1 is fast and shrinks a label image ~50x; < 0 sends it raw.
segment_list_t toMessage(const Segmentation& segmentation, int label_zlib_level = 1);
/// Throws CodecError when the (validated) message's label image does not decode.
Segmentation fromMessage(const segment_list_t& msg);

}  // namespace rgbd

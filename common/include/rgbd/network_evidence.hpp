#pragma once
// A pretrained network's evidence about a frame's segments as plain values (no LCM), made by
// dnn-detector and read by hog-detector's model; converted to and from
// rgbd::segment_evidence_list_t here (lcmtypes/segment_evidence_list_t.lcm has the units).
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace rgbd {

class segment_evidence_list_t;

/// What the network said about one segment.
struct SegmentEvidence {
  int segment_id = 0;
  cv::Rect crop;  ///< the square the network saw, frame pixels (may reach outside the frame)
  /// COCO class scores (objectness x class), [0, 1], of the network's boxes overlapping the segment.
  float backpack = 0, handbag = 0, suitcase = 0, person = 0;
  std::vector<float> embedding;  ///< pooled class features (empty = none)
};

struct NetworkEvidence {
  int64_t utime = 0;
  int64_t seq = 0;
  std::string network;   ///< the network file's name
  std::string features;  ///< how the evidence was made; a model scores only evidence made its way
  double network_ms = 0; ///< CPU time of the network's passes, milliseconds
  int num_segments = 0;  ///< segments of the frame (the evidence covers some of them)
  std::vector<SegmentEvidence> segments;

  /// The evidence of a segment; nullptr when the network did not look at it.
  const SegmentEvidence* find(int segment_id) const;
};

/// Throws std::invalid_argument when the segments' embeddings differ in length.
segment_evidence_list_t toMessage(const NetworkEvidence& evidence);
NetworkEvidence fromMessage(const segment_evidence_list_t& msg);

}  // namespace rgbd

#include "rgbd/viewer/frame_joiner.hpp"

#include <utility>

namespace rgbd::viewer {

std::optional<JoinedFrame> FrameJoiner::addFrame(RgbdFrame frame) {
  const int64_t seq = frame.seq;
  pending_[seq].frame = std::move(frame);
  return settle(seq);
}

std::optional<JoinedFrame> FrameJoiner::addSegments(Segmentation segmentation) {
  if (!options_.need_segments) return std::nullopt;
  const int64_t seq = segmentation.seq;
  pending_[seq].segmentation = std::move(segmentation);
  return settle(seq);
}

std::optional<JoinedFrame> FrameJoiner::addDetections(DetectionList detections) {
  if (!options_.need_detections) return std::nullopt;
  const int64_t seq = detections.seq;
  pending_[seq].detections = std::move(detections);
  return settle(seq);
}

std::optional<JoinedFrame> FrameJoiner::settle(int64_t seq) {
  auto it = pending_.find(seq);
  Partial& p = it->second;
  const bool complete = p.frame && (!options_.need_segments || p.segmentation) &&
                        (!options_.need_detections || p.detections);
  if (complete) {
    JoinedFrame joined{std::move(*p.frame), std::move(p.segmentation), std::move(p.detections)};
    dropped_ += std::distance(pending_.begin(), it);
    pending_.erase(pending_.begin(), std::next(it));
    return joined;
  }
  while (pending_.size() > std::max<size_t>(1, options_.capacity)) {
    pending_.erase(pending_.begin());
    ++dropped_;
  }
  return std::nullopt;
}

}  // namespace rgbd::viewer

#pragma once
// Joins a frame with its segments and detections by sequence number. The three
// arrive on different channels from different processes, out of step; a small
// bounded buffer waits for the missing parts and gives up on the oldest.
#include <cstdint>
#include <map>
#include <optional>

#include "rgbd/frame_codec.hpp"
#include "rgbd/segmentation.hpp"

namespace rgbd::viewer {

/// One frame with whatever it was joined with (absent parts were not required).
struct JoinedFrame {
  RgbdFrame frame;
  std::optional<Segmentation> segmentation;
  std::optional<DetectionList> detections;
};

class FrameJoiner {
 public:
  struct Options {
    bool need_segments = true;
    bool need_detections = true;
    size_t capacity = 8;  ///< sequence numbers waiting at once; more evicts the oldest
  };

  FrameJoiner() : FrameJoiner(Options{}) {}
  explicit FrameJoiner(Options options) : options_(options) {}

  /// Each returns the joined frame this part completed, if it completed one.
  /// Completing seq N gives up on every older incomplete seq: the pipeline
  /// keeps order, so their missing parts will never come.
  std::optional<JoinedFrame> addFrame(RgbdFrame frame);
  std::optional<JoinedFrame> addSegments(Segmentation segmentation);
  std::optional<JoinedFrame> addDetections(DetectionList detections);

  /// Sequence numbers given up on so far (evicted or overtaken).
  int64_t dropped() const { return dropped_; }
  size_t pending() const { return pending_.size(); }
  const Options& options() const { return options_; }

 private:
  struct Partial {
    std::optional<RgbdFrame> frame;
    std::optional<Segmentation> segmentation;
    std::optional<DetectionList> detections;
  };
  std::optional<JoinedFrame> settle(int64_t seq);

  Options options_;
  std::map<int64_t, Partial> pending_;
  int64_t dropped_ = 0;
};

}  // namespace rgbd::viewer

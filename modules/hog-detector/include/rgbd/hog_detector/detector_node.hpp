#pragma once
// The LCM side of hog-detector: joins RGBD_FRAME and RGBD_SEGMENTS of the same
// frame (seq and utime, common's FrameJoiner) and publishes the detections of
// every configured method on RGBD_DETECTIONS. Kept out of main.cpp so tests
// drive it in-process over memq://.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "rgbd/frame_joiner.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/segment_list_t.hpp"

namespace rgbd {

struct DetectorNodeOptions {
  std::string frame_channel = kFrameChannel;            ///< input, rgbd::frame_t
  std::string segments_channel = kSegmentsChannel;      ///< input, rgbd::segment_list_t
  std::string detections_channel = kDetectionsChannel;  ///< output, rgbd::detection_list_t
  int join_frames = 8;    ///< frames kept waiting for their segments (also their LCM queue), 1..256
  int join_segments = 2;  ///< segment lists kept waiting for their frame, 1..256
};

/// The node's methods unless configured: whitened-hog alone (a report method beside it costs
/// 3-45 ms a frame that nothing downstream reads; rgbd-eval keeps DetectorOptions' five for Table 1).
/// config/hog-detector.yaml says the same (config_defaults_test checks it).
inline DetectorOptions nodeDetectorOptions() {
  DetectorOptions options;
  options.methods = {"whitened-hog"};
  return options;
}

/// --frame-channel, --segments-channel, --detections-channel, --join-frames, --join-segments.
void addDetectorNodeOptions(CLI::App& app, DetectorNodeOptions& options);

/// The detector of the resolved options: the whitened-hog model loaded (when it is
/// among the methods), the prototypes set (when a report method is). Throws
/// std::exception with a one-line reason (bad option, missing or corrupt model or prototype).
std::unique_ptr<HogDetector> makeDetector(const DetectorOptions& options);

class DetectorNode {
 public:
  using Joiner = FrameJoiner<frame_t, segment_list_t>;

  /// Subscribes on `node`. `detector` must outlive the DetectorNode.
  DetectorNode(LcmNode& node, HogDetector& detector, DetectorNodeOptions options);

  /// Frames joined with their segments, and detection lists published.
  int64_t joined() const { return joined_; }
  int64_t published() const { return published_; }
  const Joiner& joiner() const { return joiner_; }

  /// Spins `node` until it is stopped (signal, requestStop, end of a file:// log),
  /// then logs what the detector skipped and what was not joined; returns the exit code (0).
  int run();

 private:
  void handle(std::optional<Joiner::Joined> joined);

  LcmNode& node_;
  HogDetector& detector_;
  DetectorNodeOptions options_;
  Joiner joiner_;
  int64_t joined_ = 0, published_ = 0, dropped_reported_ = 0;
};

}  // namespace rgbd

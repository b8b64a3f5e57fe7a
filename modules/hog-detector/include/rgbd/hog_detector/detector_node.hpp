#pragma once
// The LCM side of hog-detector: joins RGBD_FRAME and RGBD_SEGMENTS of the same
// frame (seq and utime, common's FrameJoiner) and publishes the detections of
// every configured method on RGBD_DETECTIONS. dnn-detector's RGBD_EVIDENCE joins too
// when it comes: while the network is alive (evidence within evidence_alive_s), a joined
// frame waits up to evidence_wait_ms for its evidence, and is decided without it when it
// does not come (the network is slower than the sensor and skips frames) or when evidence
// of a later frame comes first. Kept out of main.cpp so tests drive it in-process over memq://.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "rgbd/frame_joiner.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/segment_evidence_list_t.hpp"
#include "rgbd/segment_list_t.hpp"

namespace rgbd {

struct DetectorNodeOptions {
  std::string frame_channel = kFrameChannel;            ///< input, rgbd::frame_t
  std::string segments_channel = kSegmentsChannel;      ///< input, rgbd::segment_list_t
  std::string detections_channel = kDetectionsChannel;  ///< output, rgbd::detection_list_t
  int join_frames = 8;    ///< frames kept waiting for their segments (also their LCM queue), 1..256
  int join_segments = 2;  ///< segment lists kept waiting for their frame, 1..256
  std::string evidence_channel = "RGBD_EVIDENCE";  ///< input, rgbd::segment_evidence_list_t ("" = none)
  double evidence_wait_ms = 50;   ///< a joined frame waits this long for its evidence (0 = never waits)
  double evidence_alive_s = 2;    ///< the network counts as alive this long after its last evidence
};

/// The node's methods unless configured: whitened-hog alone (a report method beside it costs
/// 3-45 ms a frame that nothing downstream reads; rgbd-eval keeps DetectorOptions' five for Table 1).
/// config/hog-detector.yaml says the same (config_defaults_test checks it).
inline DetectorOptions nodeDetectorOptions() {
  DetectorOptions options;
  options.methods = {"whitened-hog"};
  return options;
}

/// --frame-channel, --segments-channel, --detections-channel, --join-frames, --join-segments,
/// --evidence-channel, --evidence-wait-ms, --evidence-alive-s.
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

  /// Frames joined with their segments, and detection lists published (with the network's evidence).
  int64_t joined() const { return joined_; }
  int64_t published() const { return published_; }
  int64_t publishedWithEvidence() const { return with_evidence_; }
  const Joiner& joiner() const { return joiner_; }

  /// Spins `node` until it is stopped (signal, requestStop, end of a file:// log),
  /// then logs what the detector skipped and what was not joined; returns the exit code (0).
  int run();
  /// One spin of run(): handles messages for up to timeout_ms, then decides the frames whose wait
  /// for evidence is over (tests drive the node with it).
  void spinOnce(int timeout_ms);

 private:
  struct Waiting {
    Joiner::Joined joined;
    int64_t received = 0;  ///< receipt time of the message that completed the join, us
    int64_t deadline = 0;  ///< us: decided without evidence after this
  };
  void handle(std::optional<Joiner::Joined> joined);
  void handleEvidence(const segment_evidence_list_t& evidence);
  void decide(Joiner::Joined& joined, const segment_evidence_list_t* evidence, int64_t received);
  void decideExpired(int64_t now_us);

  LcmNode& node_;
  HogDetector& detector_;
  DetectorNodeOptions options_;
  Joiner joiner_;
  std::deque<Waiting> waiting_;                   ///< joined frames waiting for their evidence, oldest first
  std::deque<segment_evidence_list_t> early_;     ///< evidence that came before its frame was joined
  int64_t last_evidence_us_ = -1;
  int64_t joined_ = 0, published_ = 0, with_evidence_ = 0, dropped_reported_ = 0;
};

}  // namespace rgbd

#include "rgbd/hog_detector/detector_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/segmentation.hpp"
#include "rgbd/status_t.hpp"

namespace rgbd {

void addDetectorNodeOptions(CLI::App& app, DetectorNodeOptions& o) {
  app.add_option("--frame-channel", o.frame_channel, "Input frames")->capture_default_str();
  app.add_option("--segments-channel", o.segments_channel, "Input segments")->capture_default_str();
  app.add_option("--detections-channel", o.detections_channel, "Output detections")->capture_default_str();
  app.add_option("--join-frames", o.join_frames, "Frames kept waiting for their segments")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--join-segments", o.join_segments, "Segment lists kept waiting for their frame")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
}

std::unique_ptr<HogDetector> makeDetector(const DetectorOptions& options) {
  const DetectorParams params = options.resolve();
  // A missing or corrupt model stops the node here, naming the file.
  auto detector = std::make_unique<HogDetector>(params);
  const bool report_method = std::any_of(params.methods.begin(), params.methods.end(),
                                         [](DetectionMethod m) { return m != DetectionMethod::kWhitenedHog; });
  // A prototype given but unused is still loaded: a wrong path is an error, not ignored.
  if (report_method || !options.prototypes.empty()) detector->setPrototypes(options.loadPrototypes());
  if (detector->scorer())
    spdlog::info("hog-detector: whitened-hog model {} ({} templates, terms {}, threshold {:.3f})",
                 params.whitened_model.empty() ? defaultModelPath() : params.whitened_model,
                 detector->scorer()->model().templates.size(), whitened::termsName(params.whitened_terms),
                 detector->whitenedThreshold());
  return detector;
}

DetectorNode::DetectorNode(LcmNode& node, HogDetector& detector, DetectorNodeOptions options)
    : node_(node),
      detector_(detector),
      options_(std::move(options)),
      joiner_(FrameJoinerOptions{true, false, size_t(std::max(1, options_.join_frames)),
                                 size_t(std::max(1, options_.join_segments))}) {
  // Frames wait for their segments, so their queue holds as many as the join buffer.
  node_.subscribe<frame_t>(
      options_.frame_channel, [this](const frame_t& msg) { handle(joiner_.addFrame(msg)); }, options_.join_frames,
      true);
  // Gaps in the segments are the segmenter's own drops, already counted by it.
  node_.subscribe<segment_list_t>(
      options_.segments_channel, [this](const segment_list_t& msg) { handle(joiner_.addSegments(msg)); }, 2, false);
  spdlog::info("hog-detector: {} prototype(s), {} -> {}, joining {} + {}", detector_.prototypeCount(),
               options_.frame_channel + "+" + options_.segments_channel, options_.detections_channel,
               options_.frame_channel, options_.segments_channel);
}

void DetectorNode::handle(std::optional<Joiner::Joined> joined) {
  if (const int64_t d = joiner_.droppedFrames() - dropped_reported_; d > 0) {
    node_.countDropped(d);
    dropped_reported_ = joiner_.droppedFrames();
  }
  if (!joined) return;
  ++joined_;
  // Called from LCM's C callback: nothing may escape from here.
  try {
    const RgbdFrame frame = decodeColour(joined->frame);  // the detectors read no depth
    const Segmentation segmentation = fromMessage(*joined->segments);
    const DetectionList list = detector_.detect(frame, segmentation);
    node_.publish(options_.detections_channel, toMessage(list));
    ++published_;
    node_.setState(status_t::STATE_OK);
  } catch (const std::exception& e) {
    // A pair that validated but does not decode (or whose segments do not fit the frame).
    node_.reject(options_.frame_channel, "frame " + std::to_string(joined->frame.seq) + ": " + e.what());
  }
}

int DetectorNode::run() {
  const int rc = node_.run();
  const DetectorStats& s = detector_.stats();
  spdlog::info("hog-detector: {} frames, {} hypotheses; skipped {} segments outside, {} too small, {} windows "
               "larger than the frame; unjoined {} frames, {} segment lists",
               s.frames, s.hypotheses, s.segments_outside, s.segments_too_small, s.windows_too_large,
               joiner_.droppedFrames(), joiner_.droppedSegments());
  return rc;
}

}  // namespace rgbd

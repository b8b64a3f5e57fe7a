// hog-detector: joins RGBD_FRAME and RGBD_SEGMENTS of the same frame and
// publishes the HOG detections of every configured window scheme on RGBD_DETECTIONS.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <optional>

#include "rgbd/config.hpp"
#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/frame_joiner.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/segmentation.hpp"
#include "rgbd/status_t.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hog-detector: HOG detection on segment images: whitened-hog (learned model, --model) and the "
               "report's prototype matching (ARL-TN-0474 sections 3.3-3.4)"};
  rgbd::NodeOptions node_options;
  node_options.module = "hog-detector";
  rgbd::addNodeOptions(app, node_options);
  rgbd::DetectorOptions detector_options;
  rgbd::addDetectorOptions(app, detector_options);
  std::string frame_channel = rgbd::kFrameChannel, segments_channel = rgbd::kSegmentsChannel,
              detections_channel = rgbd::kDetectionsChannel;
  int join_frames = 8, join_segments = 2;
  app.add_option("--frame-channel", frame_channel, "Input frames")->capture_default_str();
  app.add_option("--segments-channel", segments_channel, "Input segments")->capture_default_str();
  app.add_option("--detections-channel", detections_channel, "Output detections")->capture_default_str();
  app.add_option("--join-frames", join_frames, "Frames kept waiting for their segments")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--join-segments", join_segments, "Segment lists kept waiting for their frame")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  rgbd::enableYamlConfig(app, "hog-detector");
  const int parsed = rgbd::parseCommandLine(app, argc, argv);
  if (parsed >= 0) return parsed;

  try {
    const rgbd::DetectorParams params = detector_options.resolve();
    // A missing or corrupt model stops the node here, naming the file.
    rgbd::HogDetector detector(params);
    const bool report_method = std::any_of(params.methods.begin(), params.methods.end(),
                                           [](rgbd::DetectionMethod m) { return m != rgbd::DetectionMethod::kWhitenedHog; });
    if (report_method) detector.setPrototypes(detector_options.loadPrototypes());
    if (detector.scorer())
      spdlog::info("hog-detector: whitened-hog model {} ({} templates, terms {}, threshold {:.3f})",
                   params.whitened_model.empty() ? rgbd::defaultModelPath() : params.whitened_model,
                   detector.scorer()->model().templates.size(), rgbd::whitened::termsName(params.whitened_terms),
                   detector.whitenedThreshold());
    rgbd::LcmNode node(node_options);
    rgbd::FrameJoiner<rgbd::frame_t, rgbd::segment_list_t> joiner(static_cast<size_t>(join_frames),
                                                                  static_cast<size_t>(join_segments));
    int64_t dropped_seen = 0;
    auto handle = [&](std::optional<rgbd::FrameJoiner<rgbd::frame_t, rgbd::segment_list_t>::Joined> joined) {
      const int64_t dropped = joiner.droppedFrames();
      if (dropped > dropped_seen) node.countDropped(dropped - dropped_seen);
      dropped_seen = dropped;
      if (!joined) return;
      try {
        const rgbd::RgbdFrame frame = rgbd::decodeFrame(joined->frame);
        const rgbd::Segmentation segmentation = rgbd::fromMessage(joined->segments);
        const rgbd::DetectionList list = detector.detect(frame, segmentation);
        node.publish(detections_channel, rgbd::toMessage(list));
        node.setState(rgbd::status_t::STATE_OK);
      } catch (const std::exception& e) {
        // A pair that validated but does not decode (or whose segments do not fit the frame).
        node.reject(frame_channel, std::string("frame ") + std::to_string(joined->frame.seq) + ": " + e.what());
      }
    };
    // Frames wait for their segments, so their queue holds as many as the join buffer.
    node.subscribe<rgbd::frame_t>(
        frame_channel, [&](const rgbd::frame_t& msg) { handle(joiner.addFrame(msg)); }, join_frames, true);
    // Gaps in the segments are the segmenter's own drops, already counted by it.
    node.subscribe<rgbd::segment_list_t>(
        segments_channel, [&](const rgbd::segment_list_t& msg) { handle(joiner.addSegments(msg)); }, 2, false);
    spdlog::info("hog-detector: {} prototype(s), {} -> {}, joining {} + {}", detector.prototypeCount(),
                 frame_channel + "+" + segments_channel, detections_channel, frame_channel, segments_channel);
    const int rc = node.run();
    const rgbd::DetectorStats& s = detector.stats();
    spdlog::info("hog-detector: {} frames, {} hypotheses; skipped {} segments outside, {} too small, {} windows "
                 "larger than the frame; unjoined {} frames, {} segment lists",
                 s.frames, s.hypotheses, s.segments_outside, s.segments_too_small, s.windows_too_large,
                 joiner.droppedFrames(), joiner.droppedSegments());
    return rc;
  } catch (const std::exception& e) {
    spdlog::error("hog-detector: {}", e.what());
    return 1;
  }
}

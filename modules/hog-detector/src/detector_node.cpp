#include "rgbd/hog_detector/detector_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/network_evidence.hpp"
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
  app.add_option("--evidence-channel", o.evidence_channel,
                 "Input: dnn-detector's network evidence (\"\" = none; the model's network terms are then off)")
      ->capture_default_str();
  app.add_option("--evidence-wait-ms", o.evidence_wait_ms,
                 "While the network is alive, a frame waits this long for its evidence (0 = never waits)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--evidence-alive-s", o.evidence_alive_s,
                 "The network counts as alive this long after its last evidence")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 60.0));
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
                 detector->scorer()->model().templates.size(), whitened::termsName(detector->scorer()->terms()),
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
  // Gaps in the evidence are the network's skipped frames (it is slower than the sensor).
  if (!options_.evidence_channel.empty())
    node_.subscribe<segment_evidence_list_t>(
        options_.evidence_channel, [this](const segment_evidence_list_t& msg) { handleEvidence(msg); }, 4, false);
  spdlog::info("hog-detector: {} prototype(s), {} -> {}, joining {} + {}", detector_.prototypeCount(),
               options_.frame_channel + "+" + options_.segments_channel, options_.detections_channel,
               options_.frame_channel, options_.segments_channel);
}

namespace {

template <class A, class B>
bool sameFrame(const A& a, const B& b) {
  return a.seq == b.seq && a.utime == b.utime;
}
template <class A, class B>
bool before(const A& a, const B& b) {
  return a.seq < b.seq && a.utime < b.utime;
}

}  // namespace

void DetectorNode::handle(std::optional<Joiner::Joined> joined) {
  if (const int64_t d = joiner_.droppedFrames() - dropped_reported_; d > 0) {
    node_.countDropped(d);
    dropped_reported_ = joiner_.droppedFrames();
  }
  if (!joined) return;
  ++joined_;
  const int64_t now = nowMicros(), received = node_.handlingSince();
  for (auto e = early_.begin(); e != early_.end(); ++e)
    if (sameFrame(*e, joined->frame)) {
      const segment_evidence_list_t evidence = std::move(*e);
      early_.erase(e);
      decide(*joined, &evidence, received);
      return;
    }
  const bool alive = last_evidence_us_ >= 0 && now - last_evidence_us_ <= options_.evidence_alive_s * 1e6;
  if (!alive || options_.evidence_wait_ms <= 0) {
    decide(*joined, nullptr, received);
    return;
  }
  waiting_.push_back({std::move(*joined), received, now + static_cast<int64_t>(options_.evidence_wait_ms * 1e3)});
  // Bounded: over join_frames waiting, the oldest is decided without its evidence.
  while (waiting_.size() > static_cast<size_t>(options_.join_frames)) {
    decide(waiting_.front().joined, nullptr, waiting_.front().received);
    waiting_.pop_front();
  }
}

void DetectorNode::handleEvidence(const segment_evidence_list_t& evidence) {
  last_evidence_us_ = nowMicros();
  // Frames older than the evidence that still wait were skipped by the network: decide them now, in order.
  while (!waiting_.empty() && before(waiting_.front().joined.frame, evidence)) {
    decide(waiting_.front().joined, nullptr, waiting_.front().received);
    waiting_.pop_front();
  }
  if (!waiting_.empty() && sameFrame(waiting_.front().joined.frame, evidence)) {
    decide(waiting_.front().joined, &evidence, waiting_.front().received);
    waiting_.pop_front();
    return;
  }
  early_.push_back(evidence);  // its frame or segments are still on the way
  while (early_.size() > 4) early_.pop_front();
}

void DetectorNode::decideExpired(int64_t now_us) {
  while (!waiting_.empty() && waiting_.front().deadline <= now_us) {
    decide(waiting_.front().joined, nullptr, waiting_.front().received);
    waiting_.pop_front();
  }
}

void DetectorNode::decide(Joiner::Joined& joined, const segment_evidence_list_t* evidence, int64_t received) {
  // Called from LCM's C callback (or the spin loop): nothing may escape from here.
  try {
    const RgbdFrame frame = decodeColour(joined.frame);  // the detectors read no depth
    const Segmentation segmentation = fromMessage(*joined.segments);
    std::optional<NetworkEvidence> net;
    if (evidence) net = fromMessage(*evidence);
    const DetectionList list = detector_.detect(frame, segmentation, net ? &*net : nullptr);
    node_.publish(options_.detections_channel, toMessage(list), received);
    ++published_;
    with_evidence_ += net.has_value();
    node_.setState(status_t::STATE_OK);
  } catch (const std::exception& e) {
    // A pair that validated but does not decode (or whose segments do not fit the frame).
    node_.reject(options_.frame_channel, "frame " + std::to_string(joined.frame.seq) + ": " + e.what());
  }
}

void DetectorNode::spinOnce(int timeout_ms) {
  node_.spinOnce(waiting_.empty() ? timeout_ms : std::min(timeout_ms, 5));
  decideExpired(nowMicros());
}

int DetectorNode::run() {
  while (node_.ok()) spinOnce(50);
  // The frames still waiting when the input ends (a file:// log) are decided without evidence.
  while (!waiting_.empty()) {
    decide(waiting_.front().joined, nullptr, waiting_.front().received);
    waiting_.pop_front();
  }
  const int rc = node_.run();
  const DetectorStats& s = detector_.stats();
  spdlog::info("hog-detector: {} frames, {} hypotheses; skipped {} segments outside, {} too small, {} windows "
               "larger than the frame; unjoined {} frames, {} segment lists",
               s.frames, s.hypotheses, s.segments_outside, s.segments_too_small, s.windows_too_large,
               joiner_.droppedFrames(), joiner_.droppedSegments());
  spdlog::info("hog-detector: {} of {} detection lists with the network's evidence", with_evidence_, published_);
  return rc;
}

}  // namespace rgbd

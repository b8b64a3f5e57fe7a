#include "rgbd/dnn_detector/dnn_node.hpp"

#include <spdlog/spdlog.h>

#include <utility>

#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_joiner.hpp"
#include "rgbd/latest_worker.hpp"
#include "rgbd/segment_evidence_list_t.hpp"
#include "rgbd/segmentation.hpp"
#include "rgbd/status_t.hpp"

namespace rgbd {

struct DnnNode::Impl {
  using Joiner = FrameJoiner<frame_t, segment_list_t>;
  // Each joined pair travels with its receipt time, so the status latency is receipt to publish.
  struct Input {
    frame_t frame;
    segment_list_t segments;
    int64_t received = 0;
  };
  Impl(dnn::EvidenceExtractor& extractor, size_t join_frames)
      : joiner(FrameJoinerOptions{true, false, join_frames, 2}), worker([&extractor](const Input& in) {
          const RgbdFrame frame = decodeColour(in.frame);
          const Segmentation segmentation = fromMessage(in.segments);
          return toMessage(extractor.compute(frame.color, segmentation));
        }) {}
  Joiner joiner;
  LatestWorker<Input, segment_evidence_list_t> worker;
  int64_t dropped_reported = 0;
};

DnnNode::DnnNode(LcmNode& node, dnn::EvidenceExtractor& extractor, DnnNodeOptions options)
    : node_(node), options_(std::move(options)),
      impl_(std::make_unique<Impl>(extractor, size_t(std::max(1, options_.join_frames)))) {
  auto handle = [this](std::optional<Impl::Joiner::Joined> joined) {
    Impl& m = *impl_;
    if (const int64_t d = m.joiner.droppedFrames() - m.dropped_reported; d > 0) {
      node_.countDropped(d);
      m.dropped_reported = m.joiner.droppedFrames();
    }
    if (!joined) return;
    // A frame replaced before the network started on it is one the network had no time for.
    if (m.worker.offer(Impl::Input{std::move(joined->frame), std::move(*joined->segments), node_.handlingSince()}))
      node_.countDropped(1);
  };
  node_.subscribe<frame_t>(
      options_.frame_channel, [this, handle](const frame_t& m) { handle(impl_->joiner.addFrame(m)); },
      options_.join_frames, true);
  node_.subscribe<segment_list_t>(
      options_.segments_channel, [this, handle](const segment_list_t& m) { handle(impl_->joiner.addSegments(m)); },
      2, false);
  spdlog::info("dnn-detector: {} ({}), {} + {} -> {}", extractor.params().network, extractor.features(),
               options_.frame_channel, options_.segments_channel, options_.evidence_channel);
}

DnnNode::~DnnNode() = default;

bool DnnNode::busy() const { return impl_->worker.busy(); }

void DnnNode::spinOnce(int timeout_ms) {
  // Short waits while working: the evidence goes out within ~2 ms of being ready.
  node_.spinOnce(busy() ? std::min(timeout_ms, 2) : timeout_ms);
  while (auto r = impl_->worker.takeResult()) {
    if (r->error.empty()) {
      node_.publish(options_.evidence_channel, r->out, r->input.received);
      ++published_;
      node_.setState(status_t::STATE_OK);
    } else {
      node_.reject(options_.frame_channel, "frame " + std::to_string(r->input.frame.seq) + ": " + r->error);
    }
  }
}

int DnnNode::run() {
  while (node_.ok()) spinOnce(50);
  return node_.run();  // ok() is false: the last heartbeat and the summary line
}

}  // namespace rgbd

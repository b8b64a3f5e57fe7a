#pragma once
// The LCM side of dnn-detector: joins RGBD_FRAME and RGBD_SEGMENTS of the same frame (common's
// FrameJoiner), runs the network on a thread of its own, always on the newest joined frame (it
// is slower than the sensor: the frames it has no time for are dropped and counted), and
// publishes the evidence on RGBD_EVIDENCE. Kept out of main.cpp so tests drive it in-process.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "rgbd/dnn_detector/options.hpp"
#include "rgbd/dnn_detector/segment_evidence.hpp"
#include "rgbd/lcm_node.hpp"

namespace rgbd {

class DnnNode {
 public:
  /// Subscribes on `node`; `extractor` must outlive the DnnNode.
  DnnNode(LcmNode& node, dnn::EvidenceExtractor& extractor, DnnNodeOptions options);
  ~DnnNode();
  DnnNode(const DnnNode&) = delete;
  DnnNode& operator=(const DnnNode&) = delete;

  /// Handles messages for up to timeout_ms and publishes the evidence that is ready.
  void spinOnce(int timeout_ms);
  /// spinOnce until SIGINT/SIGTERM (or the end of a file:// log); returns the exit code (0).
  int run();
  /// True while the network works on a frame.
  bool busy() const;
  int64_t published() const { return published_; }

 private:
  struct Impl;
  LcmNode& node_;
  DnnNodeOptions options_;
  std::unique_ptr<Impl> impl_;
  int64_t published_ = 0;
};

}  // namespace rgbd

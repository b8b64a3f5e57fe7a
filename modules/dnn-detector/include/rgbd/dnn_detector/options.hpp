#pragma once
// dnn-detector's command line and config file (config/dnn-detector.yaml: keys = long options):
// the evidence's parameters and the node's channels. In the library so that the offline tools
// (rgbd-eval, the trainer) read the same file the node reads and make the same evidence.
#include <CLI/CLI.hpp>
#include <string>

#include "rgbd/dnn_detector/segment_evidence.hpp"

namespace rgbd {

inline constexpr const char* kEvidenceChannel = "RGBD_EVIDENCE";

struct DnnNodeOptions {
  std::string frame_channel = "RGBD_FRAME";         ///< input, rgbd::frame_t
  std::string segments_channel = "RGBD_SEGMENTS";   ///< input, rgbd::segment_list_t
  std::string evidence_channel = kEvidenceChannel;  ///< output, rgbd::segment_evidence_list_t
  int join_frames = 8;                              ///< frames kept waiting for their segments, 1..256
};

/// --frame-channel, --segments-channel, --evidence-channel, --join-frames.
void addDnnNodeOptions(CLI::App& app, DnnNodeOptions& options);
/// --network, --crop-px, --context, --min-crop-px, --min-points, --min-side, --max-segments,
/// --min-iou, --batch, --threads (prefixed with `prefix`, e.g. "dnn-" in rgbd-eval).
void addEvidenceOptions(CLI::App& app, dnn::EvidenceParams& params, const std::string& prefix = "");

/// The evidence parameters of a dnn-detector YAML file ("" = the project's config/dnn-detector.yaml,
/// or the built-in defaults when it is absent). Throws std::runtime_error naming the file and the key.
dnn::EvidenceParams loadEvidenceParams(const std::string& yaml_file = "");

}  // namespace rgbd

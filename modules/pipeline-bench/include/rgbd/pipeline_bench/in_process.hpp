#pragma once
// Each stage's work done in rgbd-bench's own process, on the frames of the
// bench's source: what a node costs without being a process. Beside a node's
// CPU per message it shows the overhead of the process (LCM transport, copies,
// the thread hand-over) as one number per stage.
#include <map>
#include <string>

namespace rgbd::bench {

/// CPU milliseconds a frame (thread CPU time, mean over the frames).
struct StageCost {
  double algorithm_ms = 0;      ///< the stage's own computation (CloudFilter, Segmenter, HogDetector::detect); NaN for capture
  double with_messages_ms = 0;  ///< plus decoding its input and encoding its output, as the node does per message
  int frames = 0;               ///< frames measured (after a warm-up of up to 5)
};

/// The costs of kinect-capture (encoding only: its algorithm is the source), cloud-filter,
/// segmenter and hog-detector on the first `frames` frames of `source_uri` (kinect-capture's
/// URIs), in fast or paper mode, with the YAML files of `config_dir` as the nodes read them
/// (hog-detector: whitened-hog alone; capture: raw colour and depth, as config/bench.yaml).
/// The caller sets the heap as the nodes do (rgbd::keepFreedMemory), or page faults are counted
/// that the nodes do not pay. Throws std::runtime_error with a one-line reason (source, config).
std::map<std::string, StageCost> inProcessCosts(const std::string& source_uri, bool paper_mode, int frames,
                                                const std::string& config_dir);

}  // namespace rgbd::bench

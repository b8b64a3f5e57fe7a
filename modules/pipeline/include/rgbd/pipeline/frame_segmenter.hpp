#pragma once
// The whole offline pipeline for one frame: cloud-filter then segmenter, as
// the nodes run it over LCM, without LCM. Used by rgbd-eval, the trainer,
// rgbd-segment, rgbd-segment-eval, segment-bench and the tests.
#include <string>

#include "rgbd/cloud_filter/cloud_filter.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/segmentation.hpp"
#include "rgbd/segmenter/segmenter.hpp"

namespace CLI {
class App;
}

namespace rgbd {

struct FrameSegmenterParams {
  /// The report's literal path (VoxelGrid + MLS + k-d tree) for both stages;
  /// overrides filter.paper_mode and segmenter.paper_mode.
  bool paper_mode = false;
  CloudFilterParams filter;     ///< units and defaults: cloud_filter.hpp, config/cloud-filter.yaml
  SegmenterParams segmenter;    ///< units and defaults: segmenter.hpp, config/segmenter.yaml

  /// Reads both YAML files ("" = the project's config/cloud-filter.yaml and
  /// config/segmenter.yaml, or built-in defaults when those are absent).
  /// Throws std::runtime_error naming the file and the key.
  static FrameSegmenterParams fromConfig(const std::string& filter_yaml = "", const std::string& segmenter_yaml = "",
                                         bool paper_mode = false);
};

/// Command-line options of a program that runs the pipeline: --<prefix>mode,
/// --<prefix>filter-config, --<prefix>segmenter-config. After parsing, call load().
struct FrameSegmenterOptions {
  std::string mode = "fast";
  std::string filter_config;     ///< "" = config/cloud-filter.yaml
  std::string segmenter_config;  ///< "" = config/segmenter.yaml
  FrameSegmenterParams load() const {
    return FrameSegmenterParams::fromConfig(filter_config, segmenter_config, mode == "paper");
  }
};
void addFrameSegmenterOptions(CLI::App& app, FrameSegmenterOptions& options, const std::string& prefix = "");

class FrameSegmenter {
 public:
  /// Throws std::invalid_argument naming the bad parameter.
  explicit FrameSegmenter(const FrameSegmenterParams& params);

  /// Filters and segments one frame; an empty frame or one without valid
  /// depth gives no segments. The label image is on the frame grid subsampled
  /// by label_step (see fullResolutionLabels()).
  Segmentation compute(const RgbdFrame& frame);

  Segmenter& segmenter() { return segmenter_; }

 private:
  CloudFilter filter_;
  Segmenter segmenter_;
  FilteredCloud cloud_;  ///< kept between frames: its buffers are reused
};

}  // namespace rgbd

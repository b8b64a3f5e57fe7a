#include "rgbd/dnn_detector/options.hpp"

#include <filesystem>

#include "rgbd/config.hpp"

namespace rgbd {

void addDnnNodeOptions(CLI::App& app, DnnNodeOptions& o) {
  app.add_option("--frame-channel", o.frame_channel, "Input frames")->capture_default_str();
  app.add_option("--segments-channel", o.segments_channel, "Input segments")->capture_default_str();
  app.add_option("--evidence-channel", o.evidence_channel, "Output evidence (rgbd::segment_evidence_list_t)")
      ->capture_default_str();
  app.add_option("--join-frames", o.join_frames, "Frames kept waiting for their segments")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
}

void addEvidenceOptions(CLI::App& app, dnn::EvidenceParams& p, const std::string& prefix) {
  const auto name = [&](const char* n) { return "--" + prefix + n; };
  app.add_option(name("network"), p.network, "The COCO-trained YOLOX ONNX file (default: the build's, " +
                                             dnn::defaultNetworkPath() + ")");
  app.add_option(name("crop-px"), p.crop_px, "Network input side of a segment's crop (a multiple of 32)")
      ->capture_default_str();
  app.add_option(name("context"), p.context, "Crop side = this x the longer side of the segment's box")
      ->capture_default_str();
  app.add_option(name("min-crop-px"), p.min_crop_px, "Smallest crop side, frame pixels")->capture_default_str();
  app.add_option(name("min-points"), p.min_points, "Segments of fewer cloud points are not looked at")
      ->capture_default_str();
  app.add_option(name("min-side"), p.min_side_px, "Nor those whose box is thinner (pixels)")->capture_default_str();
  app.add_option(name("max-segments"), p.max_segments,
                 "At most this many segments a frame (those nearest a backpack's size first)")
      ->capture_default_str();
  app.add_option(name("min-iou"), p.min_iou, "IoU of a network box with the segment's box to speak for it")
      ->capture_default_str();
  app.add_option(name("batch"), p.batch, "Crops per forward pass")->capture_default_str();
  app.add_option(name("threads"), p.threads, "OpenCV threads for the network (0 = OpenCV's default)")
      ->capture_default_str();
}

dnn::EvidenceParams loadEvidenceParams(const std::string& yaml_file) {
  std::string file = yaml_file;
  if (file.empty()) {
    file = configDir() + "/dnn-detector.yaml";
    if (!std::filesystem::exists(file)) return {};
  }
  dnn::EvidenceParams params;
  DnnNodeOptions node;  // the node's keys are in the same file
  CLI::App app("dnn-detector config");
  addEvidenceOptions(app, params);
  addDnnNodeOptions(app, node);
  loadYamlOptions(app, file);
  if (const std::string why = dnn::checkEvidenceParams(params); !why.empty()) throw std::runtime_error(file + ": " + why);
  return params;
}

}  // namespace rgbd

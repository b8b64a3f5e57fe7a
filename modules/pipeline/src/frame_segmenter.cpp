#include "rgbd/pipeline/frame_segmenter.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>

#include "rgbd/config.hpp"

namespace rgbd {
namespace {

std::string orDefault(const std::string& file, const std::string& module) {
  if (!file.empty()) return file;
  const std::string def = configDir() + "/" + module + ".yaml";
  return std::filesystem::exists(def) ? def : "";
}

CloudFilterParams withMode(CloudFilterParams p, bool paper) {
  p.paper_mode = paper;
  return p;
}
SegmenterParams withMode(SegmenterParams p, bool paper) {
  p.paper_mode = paper;
  return p;
}

}  // namespace

FrameSegmenterParams FrameSegmenterParams::fromConfig(const std::string& filter_yaml, const std::string& segmenter_yaml,
                                                      bool paper_mode) {
  FrameSegmenterParams p;
  p.paper_mode = paper_mode;
  const std::string f = orDefault(filter_yaml, "cloud-filter");
  const std::string s = orDefault(segmenter_yaml, "segmenter");
  if (!f.empty()) p.filter = loadCloudFilterParams(f);
  if (!s.empty()) p.segmenter = loadSegmenterParams(s);
  if (const std::string why = p.filter.problem(); !why.empty()) throw std::runtime_error(f + ": " + why);
  if (const std::string why = p.segmenter.problem(); !why.empty()) throw std::runtime_error(s + ": " + why);
  return p;
}

void addFrameSegmenterOptions(CLI::App& app, FrameSegmenterOptions& o, const std::string& prefix) {
  app.add_option("--" + prefix + "mode", o.mode, "segmentation pipeline: fast (organized) or paper (report 3.1-3.2)")
      ->check(CLI::IsMember({"fast", "paper"}))
      ->capture_default_str();
  app.add_option("--" + prefix + "filter-config", o.filter_config, "cloud-filter YAML (default config/cloud-filter.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--" + prefix + "segmenter-config", o.segmenter_config, "segmenter YAML (default config/segmenter.yaml)")
      ->check(CLI::ExistingFile);
}

FrameSegmenter::FrameSegmenter(const FrameSegmenterParams& params)
    : filter_(withMode(params.filter, params.paper_mode)), segmenter_(withMode(params.segmenter, params.paper_mode)) {}

Segmentation FrameSegmenter::compute(const RgbdFrame& frame) {
  cloud_ = filter_.compute(frame);
  Segmentation s = segmenter_.compute(cloud_);
  s.utime = frame.utime;
  s.seq = frame.seq;
  return s;
}

}  // namespace rgbd

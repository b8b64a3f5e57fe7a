// rgbd-segment: runs cloud-filter + segmenter offline and writes one 16-bit
// label PNG per frame (0 = none) on the frame's pixel grid, plus an overlay.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rgbd/config.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/drawing.hpp"
#include "rgbd/pcd_frame.hpp"
#include "rgbd/sequence_folder.hpp"

namespace fs = std::filesystem;

namespace {

struct Output {
  std::string dir;
  bool overlay = true;
  int frames = 0, segments = 0;
  double ms = 0;
};

void segmentAndWrite(rgbd::FrameSegmenter& seg, const rgbd::RgbdFrame& frame, const std::string& name, Output& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const rgbd::Segmentation s = seg.compute(frame);
  out.ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const cv::Mat labels = rgbd::fullResolutionLabels(s, frame.depth);
  const std::string base = (fs::path(out.dir) / name).string();
  if (!cv::imwrite(base + ".png", labels)) throw std::runtime_error("cannot write " + base + ".png");
  if (out.overlay && !cv::imwrite(base + "_overlay.png", rgbd::overlayLabelsBgr(frame.color, labels)))
    throw std::runtime_error("cannot write " + base + "_overlay.png");
  ++out.frames;
  out.segments += static_cast<int>(s.segments.size());
  std::cout << name << ": " << s.segments.size() << " segments\n";
}

void runLog(rgbd::FrameSegmenter& seg, const std::string& path, const std::string& channel, Output& out) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": cannot open as an LCM log");
  int rejected = 0;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel != channel) continue;
    rgbd::frame_t msg;
    const std::string why = rgbd::decodeAndValidate(ev->data, ev->datalen, msg);
    if (!why.empty()) {
      std::cerr << path << ": event " << ev->eventnum << " on " << channel << " rejected: " << why << "\n";
      ++rejected;
      continue;
    }
    const rgbd::RgbdFrame frame = rgbd::decodeFrame(msg);
    segmentAndWrite(seg, frame, std::to_string(msg.utime), out);
  }
  if (rejected) std::cerr << path << ": " << rejected << " frames rejected\n";
}

/// With several inputs each writes into DIR/<its name>/ (a second input of the same name gets
/// <name>-2, ...): two sequences of the same timestamps would otherwise overwrite each other.
std::string outputDirFor(const std::string& out_dir, const std::string& input, size_t inputs,
                         std::set<std::string>& used) {
  if (inputs < 2) return out_dir;
  fs::path p(input);
  if (!p.has_filename()) p = p.parent_path();  // "seq/" names "seq"
  const std::string stem = fs::is_directory(p) ? p.filename().string() : p.stem().string();
  std::string name = stem;
  for (int k = 2; !used.insert(name).second; ++k) name = stem + "-" + std::to_string(k);
  const std::string dir = (fs::path(out_dir) / name).string();
  fs::create_directories(dir);
  return dir;
}

/// A folder of PCD files that is not a sequence folder (no camera.yaml), e.g. mOSD's: its PCDs, sorted.
std::vector<std::string> pcdFolder(const fs::path& dir) {
  if (!fs::is_directory(dir) || fs::exists(dir / "camera.yaml")) return {};
  return rgbd::pcdFilesIn(dir.string());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "rgbd-segment: filter + segment RGB-D frames offline; writes DIR/<frame>.png (16-bit labels, 0 = none) "
      "and DIR/<frame>_overlay.png (with several inputs, DIR/<input name>/<frame>.png)");
  std::string mode = "fast", config, filter_config, out_dir, channel = "RGBD_FRAME";
  std::vector<std::string> inputs;
  bool no_overlay = false;
  app.add_option("--mode", mode, "fast (organized, ms per frame) or paper (report 3.1-3.2, ~seconds)")
      ->check(CLI::IsMember({"fast", "paper"}))
      ->capture_default_str();
  app.add_option("--config", config, "segmenter YAML (default config/segmenter.yaml)")->check(CLI::ExistingFile);
  app.add_option("--filter-config", filter_config, "cloud-filter YAML (default config/cloud-filter.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output folder (created)")->required();
  app.add_option("--channel", channel, "channel of rgbd::frame_t in an LCM log")->capture_default_str();
  app.add_flag("--no-overlay", no_overlay, "do not write the overlay images");
  app.add_option("inputs", inputs,
                 "PCD files (organized) or folders of them (e.g. ../shared/data/mosd), TUM-layout sequence folders, "
                 "or LCM logs of rgbd::frame_t")
      ->required();
  if (const int code = rgbd::parseCommandLine(app, argc, argv); code >= 0) return code;
  try {
    const rgbd::FrameSegmenterParams params = rgbd::FrameSegmenterParams::fromConfig(filter_config, config, mode == "paper");
    rgbd::FrameSegmenter seg(params);
    fs::create_directories(out_dir);
    Output out;
    out.dir = out_dir;
    out.overlay = !no_overlay;
    for (const std::string& in : inputs)
      if (!fs::exists(in)) throw std::runtime_error(in + ": no such file or folder");
    std::set<std::string> used;
    for (const std::string& in : inputs) {
      out.dir = outputDirFor(out_dir, in, inputs.size(), used);
      if (const std::vector<std::string> pcds = pcdFolder(in); !pcds.empty()) {
        for (const std::string& pcd : pcds)
          segmentAndWrite(seg, rgbd::loadPcdFrame(pcd, rgbd::kKinectPcd), fs::path(pcd).stem().string(), out);
      } else if (fs::is_directory(in)) {
        const rgbd::SequenceFolder sequence = rgbd::SequenceFolder::open(in);
        for (size_t i = 0; i < sequence.size(); ++i) segmentAndWrite(seg, sequence.load(i), sequence.frameName(i), out);
      } else if (fs::path(in).extension() == ".pcd") {
        segmentAndWrite(seg, rgbd::loadPcdFrame(in, rgbd::kKinectPcd), fs::path(in).stem().string(), out);
      } else {
        runLog(seg, in, channel, out);
      }
    }
    std::cerr << "rgbd-segment: " << out.frames << " frames, " << out.segments << " segments, "
              << (out.frames ? out.ms / out.frames : 0.0) << " ms per frame (" << mode << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rgbd-segment: " << e.what() << "\n";
    return 1;
  }
}

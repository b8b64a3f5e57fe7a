#include "rgbd/pipeline_bench/in_process.hpp"

#include <time.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "rgbd/capture/frame_source.hpp"
#include "rgbd/cloud_codec.hpp"
#include "rgbd/cloud_filter/cloud_filter.hpp"
#include "rgbd/config.hpp"
#include "rgbd/dnn_detector/options.hpp"
#include "rgbd/dnn_detector/segment_evidence.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/hog_detector/detector_node.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/segmentation.hpp"
#include "rgbd/segmenter/segmenter.hpp"

namespace rgbd::bench {
namespace {

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/// Adds the CPU ms of `f` to `total` and returns what it returned.
template <class F>
auto timed(double& total, F&& f) {
  const double t0 = threadCpuMs();
  auto out = f();
  total += threadCpuMs() - t0;
  return out;
}

/// The bytes LCM would send (what a subscriber decodes).
template <class Msg>
std::vector<uint8_t> bytesOf(const Msg& msg) {
  std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
  if (msg.encode(buf.data(), 0, static_cast<int>(buf.size())) < 0) throw std::runtime_error("LCM encoding failed");
  return buf;
}
template <class Msg>
Msg messageOf(const std::vector<uint8_t>& buf) {
  Msg msg;
  if (msg.decode(buf.data(), 0, static_cast<int>(buf.size())) < 0) throw std::runtime_error("LCM decoding failed");
  return msg;
}

std::vector<RgbdFrame> readFrames(const std::string& uri, int frames) {
  capture::SourceOptions options;
  options.uri = uri;
  std::unique_ptr<capture::FrameSource> source = capture::openSource(options);
  std::vector<RgbdFrame> out;
  while (static_cast<int>(out.size()) < frames) {
    RgbdFrame f;
    if (!source->next(f)) break;
    f.color = f.color.clone();  // a source may reuse its images' memory
    f.depth = f.depth.clone();
    out.push_back(std::move(f));
  }
  if (out.empty()) throw std::runtime_error("in-process costs: no frame from " + uri);
  return out;
}

std::unique_ptr<HogDetector> nodeDetector(const std::string& config_dir) {
  CLI::App app("hog-detector config");
  DetectorOptions options = nodeDetectorOptions();
  addDetectorOptions(app, options);
  DetectorNodeOptions node_options;  // read so that the node's keys of the file parse; not used here
  addDetectorNodeOptions(app, node_options);
  loadYamlOptions(app, config_dir + "/hog-detector.yaml");
  return makeDetector(options);
}

}  // namespace

std::map<std::string, StageCost> inProcessCosts(const std::string& source_uri, bool paper_mode, int frames,
                                                const std::string& config_dir) {
  // First pass: the frames, read once (the bench's capture replays them from memory too).
  const std::vector<RgbdFrame> input = readFrames(source_uri, frames);
  CloudFilterParams filter_params = loadCloudFilterParams(config_dir + "/cloud-filter.yaml");
  filter_params.paper_mode = paper_mode;
  SegmenterParams segmenter_params = loadSegmenterParams(config_dir + "/segmenter.yaml");
  segmenter_params.paper_mode = paper_mode;
  CloudFilter filter(filter_params);
  Segmenter segmenter(segmenter_params);
  const std::unique_ptr<HogDetector> detector = nodeDetector(config_dir);
  // The network's evidence as dnn-detector makes it (its YAML), when its network file is there.
  std::unique_ptr<dnn::EvidenceExtractor> network;
  if (dnn::EvidenceParams p = loadEvidenceParams(config_dir + "/dnn-detector.yaml");
      std::filesystem::exists(p.network.empty() ? dnn::defaultNetworkPath() : p.network))
    network = std::make_unique<dnn::EvidenceExtractor>(p);
  const FrameEncoding raw{ColorEncoding::kRaw, 90, DepthEncoding::kRaw, 1};
  // Second pass: each stage as its node runs it, message in and message out.
  std::map<std::string, StageCost> cost;
  StageCost& capture = cost["kinect-capture"];
  StageCost& filtering = cost["cloud-filter"];
  StageCost& segmenting = cost["segmenter"];
  StageCost& detecting = cost["hog-detector"];
  StageCost* evidence_cost = network ? &cost["dnn-detector"] : nullptr;
  FilteredCloud cloud, received;
  // The first frames warm the caches, the heap and OpenCV's tables, as a node's first frames do.
  const size_t warmup = std::min<size_t>(5, input.size() / 4);
  for (size_t k = 0; k < input.size(); ++k) {
    if (k == warmup)
      for (auto& [name, c] : cost) c = StageCost{};
    const RgbdFrame& frame = input[k];
    const std::vector<uint8_t> frame_bytes = timed(capture.with_messages_ms, [&] { return bytesOf(encodeFrame(frame, raw)); });
    double io = 0;
    const RgbdFrame decoded = timed(io, [&] { return decodeFrame(messageOf<frame_t>(frame_bytes)); });
    timed(filtering.algorithm_ms, [&] { filter.compute(decoded, cloud); return 0; });
    const std::vector<uint8_t> cloud_bytes = timed(io, [&] { return bytesOf(toMessage(cloud)); });
    filtering.with_messages_ms += io;
    io = 0;
    timed(io, [&] { fromMessage(messageOf<point_cloud_t>(cloud_bytes), received); return 0; });
    const Segmentation seg = timed(segmenting.algorithm_ms, [&] { return segmenter.compute(received); });
    const std::vector<uint8_t> seg_bytes = timed(io, [&] { return bytesOf(toMessage(seg)); });
    segmenting.with_messages_ms += io;
    io = 0;
    const RgbdFrame seen = timed(io, [&] { return decodeColour(messageOf<frame_t>(frame_bytes)); });
    const Segmentation segs = timed(io, [&] { return fromMessage(messageOf<segment_list_t>(seg_bytes)); });
    std::optional<NetworkEvidence> evidence;
    if (network) {
      double net_io = io;  // the same decoded frame and segments as hog-detector's (each node decodes its own)
      const NetworkEvidence e = timed(evidence_cost->algorithm_ms, [&] { return network->compute(seen.color, segs); });
      const std::vector<uint8_t> e_bytes = timed(net_io, [&] { return bytesOf(toMessage(e)); });
      evidence_cost->with_messages_ms += net_io;
      evidence = timed(io, [&] { return fromMessage(messageOf<segment_evidence_list_t>(e_bytes)); });
    }
    const DetectionList list = timed(detecting.algorithm_ms, [&] {
      return detector->detect(seen, segs, evidence ? &*evidence : nullptr);
    });
    timed(io, [&] { return bytesOf(toMessage(list)); });
    detecting.with_messages_ms += io;
  }
  for (auto& [name, c] : cost) {
    c.frames = static_cast<int>(input.size() - warmup);
    c.with_messages_ms += c.algorithm_ms;
    c.algorithm_ms /= c.frames;
    c.with_messages_ms /= c.frames;
  }
  capture.algorithm_ms = std::numeric_limits<double>::quiet_NaN();  // its algorithm is the source
  return cost;
}

}  // namespace rgbd::bench

// The offline evaluation and the deployed pipeline see the same thing: a
// generated sequence played by kinect-capture (lossless: raw colour, zlib depth,
// slow enough that nothing is dropped) through cloud-filter (float cloud
// encoding: the default grid encoding's int16 normals move a point across a
// segment border now and then, e.g. a score by 5e-5), segmenter and
// hog-detector as separate processes over udpm (in a private network namespace)
// gives, frame by frame, the detections FrameSegmenter + HogDetector compute in
// this process with the same configs and the detector's defaults.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>

#include "rgbd/config.hpp"
#include "rgbd/detection_list_t.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/sequence_folder.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608";

// The detector options the hog-detector node runs with: its defaults plus the
// detector keys of config/hog-detector.yaml (the node-only keys, channels and
// join buffers, are left out: they do not change a detection).
rgbd::DetectorOptions nodeDetectorOptions(const std::string& tmp) {
  CLI::App app;
  rgbd::DetectorOptions options;
  rgbd::addDetectorOptions(app, options);
  const std::string file = rgbd::configDir() + "/hog-detector.yaml";
  if (!fs::exists(file)) return options;
  YAML::Node keep(YAML::NodeType::Map);
  for (const auto& kv : YAML::LoadFile(file)) {
    std::string key = kv.first.as<std::string>();
    std::replace(key.begin(), key.end(), '_', '-');
    if (app.get_option_no_throw("--" + key)) keep[kv.first] = kv.second;
  }
  const std::string filtered = tmp + "/detector-keys.yaml";
  std::ofstream(filtered) << keep << "\n";
  rgbd::loadYamlOptions(app, filtered);
  return options;
}

std::map<int64_t, rgbd::DetectionList> readDetections(const std::string& path) {
  std::map<int64_t, rgbd::DetectionList> out;
  lcm::LogFile log(path, "r");
  if (!log.good()) return out;
  for (const lcm::LogEvent* e = log.readNextEvent(); e; e = log.readNextEvent()) {
    if (e->channel != "RGBD_DETECTIONS") continue;  // the detector's default channel
    rgbd::detection_list_t m;
    if (rgbd::decodeAndValidate(e->data, e->datalen, m).empty()) out[m.utime] = rgbd::fromMessage(m);
  }
  return out;
}

TEST(PipelineEquivalence, ProcessesOverLcmGiveTheOfflineDetections) {
  RGBD_REQUIRE_NETNS();
  const std::string bin = rgbd::test::binDir();
  for (const char* p : {"rgbd-synth", "kinect-capture", "cloud-filter", "segmenter", "hog-detector"})
    if (!fs::exists(bin + "/" + p)) GTEST_SKIP() << p << " not built (needs the synth, capture, segmentation and detector modules)";
  rgbd::test::TempDir dir;
  const std::string seq_dir = dir.str() + "/seg09-floor", log = dir.str() + "/run.lcmlog";
  constexpr int kFrames = 6;
  const auto synth = rgbd::test::runShell(bin + "/rgbd-synth --preset seg09-floor --frames " + std::to_string(kFrames) +
                                          " --out " + seq_dir + " 2>&1");
  ASSERT_EQ(synth.exit_code, 0) << synth.output;

  // Consumers first; frames 30 Hz apart played at 0.03x (1.1 s apart) so that no queue overflows
  // on a loaded machine; recorded capture times, so that each detection names its frame.
  const rgbd::test::CommandResult r = rgbd::test::runInPrivateNetwork(
      "export LCM_DEFAULT_URL='" + kUrl + "'\n" +
      "lcm-logger --quiet " + log + " &\nL=$!\n" +
      bin + "/hog-detector &\nD=$!\n" + bin + "/segmenter &\nS=$!\n" + bin + "/cloud-filter --cloud-encoding float &\nF=$!\nsleep 2\n" +
      bin + "/kinect-capture --source tum:" + seq_dir +
      " --color-encoding raw --depth-encoding zlib --speed 0.03 --stamp recorded\necho capture-exit=$?\n"
      "sleep 4\nkill -INT $F $S $D\nwait $F $S $D\necho nodes-exit=$?\nkill -INT $L\nwait $L\n");
  ASSERT_NE(r.output.find("capture-exit=0"), std::string::npos) << r.output;
  const auto got = readDetections(log);

  const rgbd::SequenceFolder seq = rgbd::SequenceFolder::open(seq_dir);
  ASSERT_EQ(seq.size(), static_cast<size_t>(kFrames));
  const rgbd::DetectorOptions options = nodeDetectorOptions(dir.str());
  rgbd::HogDetector detector(options.resolve());
  detector.setPrototypes(options.loadPrototypes());
  rgbd::FrameSegmenter segmenter(rgbd::FrameSegmenterParams::fromConfig());
  ASSERT_EQ(got.size(), static_cast<size_t>(kFrames)) << "a frame was dropped or not detected\n" << r.output;
  int with_detections = 0;
  for (size_t i = 0; i < seq.size(); ++i) {
    rgbd::RgbdFrame frame = seq.load(i);
    frame.utime = std::llround(seq.timestamp(i) * 1e6);
    frame.seq = static_cast<int64_t>(i);
    const auto it = got.find(frame.utime);
    ASSERT_NE(it, got.end()) << "no detections logged for frame " << i << " (utime " << frame.utime << ")";
    const rgbd::DetectionList want = detector.detect(frame, segmenter.compute(frame));
    const rgbd::DetectionList& g = it->second;
    ASSERT_EQ(g.detections.size(), want.detections.size()) << "frame " << i;
    EXPECT_EQ(g.best, want.best) << "frame " << i;
    with_detections += !want.detections.empty();
    for (size_t k = 0; k < want.detections.size(); ++k) {
      const rgbd::Detection &a = g.detections[k], &b = want.detections[k];
      EXPECT_EQ(a.method, b.method) << "frame " << i << " detection " << k;
      EXPECT_EQ(a.segment_id, b.segment_id) << "frame " << i << " detection " << k;
      EXPECT_EQ(a.box, b.box) << "frame " << i << " detection " << k;
      EXPECT_NEAR(a.score, b.score, 1e-5f * std::max(1.0f, std::fabs(b.score))) << "frame " << i << " detection " << k;
    }
  }
  EXPECT_EQ(with_detections, kFrames);  // a run that detects nothing would prove nothing
}

}  // namespace

// rgbd-synth: writes the generated office sequences as TUM folders (and
// optionally as an LCM log of rgbd.frame_t on RGBD_FRAME).
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "rgbd/config.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/sequence_folder.hpp"
#include "rgbd/synth/generator.hpp"

namespace {

std::vector<rgbd::BoxLabel> toBoxLabels(const std::vector<rgbd::synth::LabelBox>& labels) {
  std::vector<rgbd::BoxLabel> out;
  for (const auto& l : labels) out.push_back({l.box, l.label});
  return out;
}

struct SynthOptions {
  std::string preset_name, out_dir, texture, lcm_log, channel = rgbd::kFrameChannel, prototype_out;
  bool suite = false, list = false, no_noise = false;
  int frames = 30, min_visible = 150;
  uint64_t seed = 1;
};

void addOptions(CLI::App& app, SynthOptions& o) {
  auto* preset_opt = app.add_option("--preset", o.preset_name, "one preset sequence (see --list)");
  auto* suite_opt = app.add_flag("--suite", o.suite, "all 13 presets, one folder each under --out");
  preset_opt->excludes(suite_opt);
  app.add_flag("--list", o.list, "print the preset names and what each exercises, then exit");
  app.add_option("--out", o.out_dir, "output folder: the sequence folder (--preset) or the parent of all (--suite)");
  app.add_option("--frames", o.frames, "frames per sequence")->check(CLI::Range(1, 100000));
  app.add_option("--seed", o.seed, "random seed: the same seed gives the same bytes");
  app.add_option("--texture", o.texture, "a photo (any OpenCV-readable image) to print on the front of every bag")
      ->check(CLI::ExistingFile);
  app.add_option("--min-visible-pixels", o.min_visible, "bags with fewer visible pixels get no label")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-noise", o.no_noise, "write the ideal images (no Kinect noise, blur or misregistration)");
  app.add_option("--lcm-log", o.lcm_log, "also write every frame as rgbd.frame_t to this LCM log file");
  app.add_option("--channel", o.channel, "channel of the frames in --lcm-log");
  app.add_option("--prototype-out", o.prototype_out,
                 "write a prototype image for hog-detector (PNG, alpha = the bag's mask): the first bag of frame 0 "
                 "of --preset (default seg09-floor) rendered without noise");
}

/// --prototype-out: the first bag of frame 0, noiseless and close up, as BGRA with the bag's mask as
/// alpha. Returns 0, or 1 with a line on stderr.
int writePrototype(const SynthOptions& o) {
  rgbd::synth::SequenceSpec spec = rgbd::synth::preset(o.preset_name.empty() ? "seg09-floor" : o.preset_name);
  spec.noise.enabled = false;
  // Closer than the sequence's camera (40% of its distance to the look-at point), so the
  // prototype has the report's scale of a few hundred pixels; steady, no tremor.
  auto& cam = spec.camera;
  cam.start = cam.look_start + 0.4f * (cam.start - cam.look_start);
  cam.end = cam.start;
  cam.look_end = cam.look_start;
  cam.jitter_m = 0;
  cam.jitter_deg = 0;
  const rgbd::synth::SynthFrame f = rgbd::synth::SequenceGenerator(spec, o.seed).render(0);
  if (f.labels.empty()) {
    std::cerr << "rgbd-synth: frame 0 of " << spec.name << " shows no bag to make a prototype of\n";
    return 1;
  }
  const cv::Rect box = f.labels.front().box;
  cv::Mat bgr, bgra;
  cv::cvtColor(f.frame.color(box), bgr, cv::COLOR_RGB2BGR);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  std::vector<cv::Mat> channels;
  cv::split(bgra, channels);
  channels[3] = (f.bag_ids(box) == 1);
  cv::merge(channels, bgra);
  if (!cv::imwrite(o.prototype_out, bgra)) {
    std::cerr << "rgbd-synth: cannot write " << o.prototype_out << "\n";
    return 1;
  }
  std::cout << "prototype " << box.width << "x" << box.height << " from " << spec.name << " -> " << o.prototype_out
            << "\n";
  return 0;
}

void writeLogEvent(lcm::LogFile& log, const rgbd::RgbdFrame& frame, const std::string& channel,
                   const std::string& path) {
  const rgbd::frame_t msg = rgbd::encodeFrame(frame, rgbd::FrameEncoding{});
  std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = frame.utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  if (log.writeEvent(&ev) != 0) throw std::runtime_error("cannot write to the LCM log '" + path + "'");
}

/// One preset's sequence: rendered frame by frame into its folder and/or the LCM log (`seq` counts
/// on across presets). Prints its frame count, labelled frames and time.
void writeSequence(const SynthOptions& o, const std::string& name, const cv::Mat& photo, lcm::LogFile* log,
                   int64_t& seq) {
  rgbd::synth::SequenceSpec spec = rgbd::synth::preset(name);
  spec.frames = o.frames;
  spec.min_visible_pixels = o.min_visible;
  if (o.no_noise) spec.noise.enabled = false;
  if (!photo.empty()) {
    spec.photo = photo;
    for (auto& b : spec.bags) b.use_photo = true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  rgbd::synth::SequenceGenerator gen(spec, o.seed);
  std::unique_ptr<rgbd::SequenceWriter> writer;
  if (!o.out_dir.empty()) {
    const std::string path = o.suite ? (std::filesystem::path(o.out_dir) / name).string() : o.out_dir;
    writer = std::make_unique<rgbd::SequenceWriter>(path, spec.camera_model, 5000.0);
  }
  int labelled = 0;
  for (int i = 0; i < gen.size(); ++i) {
    rgbd::synth::SynthFrame f = gen.render(i);
    if (!f.labels.empty()) ++labelled;
    if (writer) writer->write(f.frame, f.frame.utime * 1e-6, toBoxLabels(f.labels));
    if (log) {
      f.frame.seq = seq++;
      writeLogEvent(*log, f.frame, o.channel, o.lcm_log);
    }
  }
  if (writer) writer->close();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << name << ": " << gen.size() << " frames, " << labelled << " with a visible bag, " << s << " s\n";
}

/// The sequences of --preset or --suite. Returns the exit code.
int writeSequences(const SynthOptions& o) {
  cv::Mat photo;
  if (!o.texture.empty()) {
    cv::Mat bgr = cv::imread(o.texture, cv::IMREAD_COLOR);
    if (bgr.empty()) {
      std::cerr << "rgbd-synth: cannot read the image '" << o.texture << "'\n";
      return 2;
    }
    cv::cvtColor(bgr, photo, cv::COLOR_BGR2RGB);
  }
  std::unique_ptr<lcm::LogFile> log;
  if (!o.lcm_log.empty()) {
    log = std::make_unique<lcm::LogFile>(o.lcm_log, "w");
    if (!log->good()) {
      std::cerr << "rgbd-synth: cannot write the LCM log '" << o.lcm_log << "'\n";
      return 2;
    }
  }
  int64_t seq = 0;
  for (const std::string& name : o.suite ? rgbd::synth::presetNames() : std::vector<std::string>{o.preset_name})
    writeSequence(o, name, photo, log.get(), seq);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-synth: a virtual Kinect in a procedural office. Writes RGB-D sequences with backpacks and\n"
               "their ground-truth boxes as TUM folders (rgb/, depth/, rgb.txt, depth.txt, camera.yaml, labels.csv)."};
  SynthOptions o;
  addOptions(app, o);
  rgbd::enableYamlConfig(app, "synth");
  if (const int rc = rgbd::parseCommandLine(app, argc, argv); rc >= 0) return rc;

  if (o.list) {
    for (const auto& n : rgbd::synth::presetNames()) std::cout << n << "  " << rgbd::synth::preset(n).description << "\n";
    return 0;
  }
  try {
    if (!o.prototype_out.empty()) {
      if (const int rc = writePrototype(o); rc != 0) return rc;
      if (o.preset_name.empty() && !o.suite) return 0;
    }
    if (o.preset_name.empty() && !o.suite) {
      std::cerr << "rgbd-synth: give --preset NAME or --suite (see --list)\n";
      return 2;
    }
    if (o.out_dir.empty() && o.lcm_log.empty()) {
      std::cerr << "rgbd-synth: give --out DIR (and/or --lcm-log FILE)\n";
      return 2;
    }
    return writeSequences(o);
  } catch (const std::exception& e) {
    std::cerr << "rgbd-synth: " << e.what() << "\n";
    return 1;
  }
}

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-synth: a virtual Kinect in a procedural office. Writes RGB-D sequences with backpacks and\n"
               "their ground-truth boxes as TUM folders (rgb/, depth/, rgb.txt, depth.txt, camera.yaml, labels.csv)."};
  std::string preset_name, out_dir, texture, lcm_log, channel = rgbd::kFrameChannel;
  bool suite = false, list = false, no_noise = false;
  int frames = 30, min_visible = 150;
  uint64_t seed = 1;
  auto* preset_opt = app.add_option("--preset", preset_name, "one preset sequence (see --list)");
  auto* suite_opt = app.add_flag("--suite", suite, "all 13 presets, one folder each under --out");
  preset_opt->excludes(suite_opt);
  app.add_flag("--list", list, "print the preset names and what each exercises, then exit");
  app.add_option("--out", out_dir, "output folder: the sequence folder (--preset) or the parent of all (--suite)");
  app.add_option("--frames", frames, "frames per sequence")->check(CLI::Range(1, 100000));
  app.add_option("--seed", seed, "random seed: the same seed gives the same bytes");
  app.add_option("--texture", texture, "a photo (any OpenCV-readable image) to print on the front of every bag")
      ->check(CLI::ExistingFile);
  app.add_option("--min-visible-pixels", min_visible, "bags with fewer visible pixels get no label")->check(CLI::NonNegativeNumber);
  app.add_flag("--no-noise", no_noise, "write the ideal images (no Kinect noise, blur or misregistration)");
  app.add_option("--lcm-log", lcm_log, "also write every frame as rgbd.frame_t to this LCM log file");
  app.add_option("--channel", channel, "channel of the frames in --lcm-log");
  std::string prototype_out;
  app.add_option("--prototype-out", prototype_out,
                 "write a prototype image for hog-detector (PNG, alpha = the bag's mask): the first bag of frame 0 "
                 "of --preset (default seg09-floor) rendered without noise");
  rgbd::enableYamlConfig(app, "synth");
  if (const int rc = rgbd::parseCommandLine(app, argc, argv); rc >= 0) return rc;

  if (list) {
    for (const auto& n : rgbd::synth::presetNames()) std::cout << n << "  " << rgbd::synth::preset(n).description << "\n";
    return 0;
  }
  if (!prototype_out.empty()) {
    try {
      rgbd::synth::SequenceSpec spec = rgbd::synth::preset(preset_name.empty() ? "seg09-floor" : preset_name);
      spec.noise.enabled = false;
      // Closer than the sequence's camera (40% of its distance to the look-at point), so the
      // prototype has the report's scale of a few hundred pixels; steady, no tremor.
      auto& cam = spec.camera;
      cam.start = cam.look_start + 0.4f * (cam.start - cam.look_start);
      cam.end = cam.start;
      cam.look_end = cam.look_start;
      cam.jitter_m = 0;
      cam.jitter_deg = 0;
      const rgbd::synth::SynthFrame f = rgbd::synth::SequenceGenerator(spec, seed).render(0);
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
      if (!cv::imwrite(prototype_out, bgra)) {
        std::cerr << "rgbd-synth: cannot write " << prototype_out << "\n";
        return 1;
      }
      std::cout << "prototype " << box.width << "x" << box.height << " from " << spec.name << " -> " << prototype_out << "\n";
      if (preset_name.empty() && !suite) return 0;
    } catch (const std::exception& e) {
      std::cerr << "rgbd-synth: " << e.what() << "\n";
      return 1;
    }
  }
  if (preset_name.empty() && !suite) {
    std::cerr << "rgbd-synth: give --preset NAME or --suite (see --list)\n";
    return 2;
  }
  if (out_dir.empty() && lcm_log.empty()) {
    std::cerr << "rgbd-synth: give --out DIR (and/or --lcm-log FILE)\n";
    return 2;
  }
  try {
    cv::Mat photo;
    if (!texture.empty()) {
      cv::Mat bgr = cv::imread(texture, cv::IMREAD_COLOR);
      if (bgr.empty()) {
        std::cerr << "rgbd-synth: cannot read the image '" << texture << "'\n";
        return 2;
      }
      cv::cvtColor(bgr, photo, cv::COLOR_BGR2RGB);
    }
    std::vector<std::string> names = suite ? rgbd::synth::presetNames() : std::vector<std::string>{preset_name};
    std::unique_ptr<lcm::LogFile> log;
    if (!lcm_log.empty()) {
      log = std::make_unique<lcm::LogFile>(lcm_log, "w");
      if (!log->good()) {
        std::cerr << "rgbd-synth: cannot write the LCM log '" << lcm_log << "'\n";
        return 2;
      }
    }
    int64_t seq = 0;
    for (const std::string& name : names) {
      rgbd::synth::SequenceSpec spec = rgbd::synth::preset(name);
      spec.frames = frames;
      spec.min_visible_pixels = min_visible;
      if (no_noise) spec.noise.enabled = false;
      if (!photo.empty()) {
        spec.photo = photo;
        for (auto& b : spec.bags) b.use_photo = true;
      }
      const auto t0 = std::chrono::steady_clock::now();
      rgbd::synth::SequenceGenerator gen(spec, seed);
      std::unique_ptr<rgbd::SequenceWriter> writer;
      if (!out_dir.empty()) {
        const std::string path = suite ? (std::filesystem::path(out_dir) / name).string() : out_dir;
        writer = std::make_unique<rgbd::SequenceWriter>(path, spec.camera_model, 5000.0);
      }
      int labelled = 0;
      for (int i = 0; i < gen.size(); ++i) {
        rgbd::synth::SynthFrame f = gen.render(i);
        if (!f.labels.empty()) ++labelled;
        if (writer) writer->write(f.frame, f.frame.utime * 1e-6, toBoxLabels(f.labels));
        if (log) {
          f.frame.seq = seq++;
          const rgbd::frame_t msg = rgbd::encodeFrame(f.frame, rgbd::FrameEncoding{});
          std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
          msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
          lcm::LogEvent ev;
          ev.eventnum = 0;
          ev.timestamp = f.frame.utime;
          ev.channel = channel;
          ev.datalen = static_cast<int32_t>(buf.size());
          ev.data = buf.data();
          if (log->writeEvent(&ev) != 0) throw std::runtime_error("cannot write to the LCM log '" + lcm_log + "'");
        }
      }
      if (writer) writer->close();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << name << ": " << gen.size() << " frames, " << labelled << " with a visible bag, " << s << " s\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "rgbd-synth: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// rgbd-eval: the report's Table 1 offline. For every labelled sequence folder it
// runs cloud-filter + segmenter (FrameSegmenter) and the HOG detector in one
// process, with the same libraries as the nodes, and scores the best detection
// of each window scheme per frame; with --modes fast,paper both segmentation
// modes on the same frames (paper rows named "<method> (paper)").
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/evaluation/report.hpp"
#include "rgbd/evaluation/table1.hpp"
#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/sequence_folder.hpp"

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The frame with its labelled boxes (white) and each method's best detection in
// the method's report colour (any number of methods).
cv::Mat drawDetections(const rgbd::RgbdFrame& frame, const rgbd::DetectionList& list,
                       const std::vector<rgbd::DetectionMethod>& methods, const std::vector<cv::Rect>& labels,
                       const std::string& mode) {
  cv::Mat img = frame.color.clone();
  for (const cv::Rect& r : labels) cv::rectangle(img, r, {255, 255, 255}, 2);
  int line = 0;
  for (size_t i = 0; i < methods.size(); ++i) {
    const rgbd::DetectionMethod m = methods[i];
    const int b = rgbd::bestOf(list, m);
    const cv::Scalar c = rgbd::rowColourRgb(i);
    std::string text = rgbd::methodName(m) + ": none";
    if (b >= 0) {
      const rgbd::Detection& d = list.detections[b];
      cv::rectangle(img, d.box, c, 2);
      cv::circle(img, d.center(), 4, c, cv::FILLED);
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s: %.3f (hog %.3f x size %.2f) s=%.1f seg %d%s", rgbd::methodName(m).c_str(),
                    d.score, d.hog_score, d.size_weight, d.prototype_scale, d.segment_id,
                    labels.empty() ? "" : rgbd::centreInside(d.box, labels) ? " OK" : " miss");
      text = buf;
    }
    const cv::Point at(6, 16 + 16 * line++);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
  }
  if (!mode.empty()) {
    const cv::Point at(6, img.rows - 8);
    cv::putText(img, mode + " segmentation", at, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(img, mode + " segmentation", at, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
  }
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

std::string duration(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
  return buf;
}

struct ModeRun {
  std::string mode, suffix;
  std::unique_ptr<rgbd::FrameSegmenter> segmenter;
  std::unique_ptr<rgbd::HogDetector> detector;
  std::unique_ptr<rgbd::Table1Builder> table;
  double seg_ms = 0, det_ms = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-eval: the report's Table 1 (fraction of frames with a correct detection per window scheme) "
               "on labelled sequence folders (TUM layout with labels.csv); writes table1.json, table1.md, "
               "table1.csv, frames.csv (each method's best detection and its outcome per frame) and report.html "
               "(self-contained: plots and example frames inline)"};
  rgbd::DetectorOptions detector_options;
  rgbd::addDetectorOptions(app, detector_options);
  rgbd::FrameSegmenterOptions segmenter_options;
  rgbd::addFrameSegmenterOptions(app, segmenter_options);
  std::string out_dir, title = "rgbd-eval: Table 1";
  std::vector<std::string> sequences, modes;
  int max_frames = 0, examples_per = 2;
  double voc_iou = 0.5, progress_s = 5.0;
  bool draw = false;
  app.add_option("--out", out_dir, "Output folder: table1.json, table1.md, table1.csv, frames.csv, report.html (and drawings with --draw)")
      ->required();
  app.add_option("--modes", modes,
                 "Segmentation modes to run on the same frames, e.g. fast,paper (overrides --mode); with more than "
                 "one, the rows of a mode other than fast are named '<method> (<mode>)'")
      ->delimiter(',')
      ->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--max-frames", max_frames, "Frames per sequence at most (0 = all)")->capture_default_str();
  app.add_flag("--draw", draw, "Write OUT/<sequence>/<frame>.png with each method's best detection "
                               "(<frame>-<mode>.png for the further modes)");
  app.add_option("--examples", examples_per,
                 "Example frames per sequence and mode in report.html: a correct and a missed one of the first "
                 "method alternately (0 = none)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  app.add_option("--voc-iou", voc_iou, "IoU a hypothesis needs with a labelled box to be true (PASCAL VOC: 0.5)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_option("--progress-every", progress_s, "Seconds between progress lines on stderr (0 = only per sequence)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--title", title, "Title of report.html")->capture_default_str();
  app.add_option("sequences", sequences, "Sequence folders (SEQ/rgb.txt, depth.txt, camera.yaml, labels.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // Progress and warnings go to stderr: stdout carries the tables.
  spdlog::set_default_logger(spdlog::stderr_color_mt("rgbd-eval"));
  spdlog::set_pattern("[%H:%M:%S] %v");

  try {
    if (modes.empty()) modes = {segmenter_options.mode};
    for (size_t i = 0; i < modes.size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if (modes[i] == modes[k]) throw std::invalid_argument("--modes lists '" + modes[i] + "' twice");
    const rgbd::DetectorParams params = detector_options.resolve();
    const std::vector<rgbd::Prototype> prototypes = detector_options.loadPrototypes();
    std::vector<ModeRun> runs;
    for (const std::string& mode : modes) {
      ModeRun r;
      r.mode = mode;
      r.suffix = modes.size() > 1 && mode != "fast" ? " (" + mode + ")" : "";
      r.segmenter = std::make_unique<rgbd::FrameSegmenter>(rgbd::FrameSegmenterParams::fromConfig(
          segmenter_options.filter_config, segmenter_options.segmenter_config, mode == "paper"));
      r.detector = std::make_unique<rgbd::HogDetector>(params);
      r.detector->setPrototypes(prototypes);
      r.table = std::make_unique<rgbd::Table1Builder>(params.methods, voc_iou);
      runs.push_back(std::move(r));
    }
    // Open every folder first: a bad one fails before a long run, and the total is known.
    std::vector<rgbd::SequenceFolder> folders;
    size_t total = 0;
    for (const std::string& path : sequences) {
      folders.push_back(rgbd::SequenceFolder::open(path));
      const size_t n = folders.back().size();
      total += max_frames > 0 ? std::min(n, static_cast<size_t>(max_frames)) : n;
    }
    fs::create_directories(out_dir);
    std::vector<rgbd::ExampleFrame> examples;
    const auto start = Clock::now();
    auto last_progress = start;
    size_t done = 0;
    auto eta = [&]() {
      const double el = std::chrono::duration<double>(Clock::now() - start).count();
      return done > 0 ? duration(el / done * (total - done)) : std::string("?");
    };
    for (const rgbd::SequenceFolder& seq : folders) {
      if (!seq.hasLabels()) spdlog::warn("{}: no labels.csv; its frames cannot be scored", seq.path());
      for (ModeRun& r : runs) {
        r.table->beginSequence(seq.name(), seq.hasLabels());
        r.seg_ms = r.det_ms = 0;
      }
      std::vector<std::vector<int>> shown(runs.size(), std::vector<int>(2, 0));  // [run][correct?]
      const size_t n = max_frames > 0 ? std::min(seq.size(), static_cast<size_t>(max_frames)) : seq.size();
      for (size_t i = 0; i < n; ++i) {
        rgbd::RgbdFrame frame = seq.load(i);
        frame.seq = static_cast<int64_t>(i);
        frame.utime = static_cast<int64_t>(seq.timestamp(i) * 1e6);
        std::vector<cv::Rect> labels;
        for (const rgbd::BoxLabel& l : seq.labels(i)) labels.push_back(l.box);
        for (size_t k = 0; k < runs.size(); ++k) {
          ModeRun& r = runs[k];
          const auto t0 = Clock::now();
          const rgbd::Segmentation segmentation = r.segmenter->compute(frame);
          const auto t1 = Clock::now();
          const rgbd::DetectionList list = r.detector->detect(frame, segmentation);
          const auto t2 = Clock::now();
          r.seg_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
          r.det_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
          r.table->addFrame(list, labels, seq.timestamp(i));
          const std::string tag = k == 0 ? "" : "-" + r.mode;
          const std::string rel = seq.name() + "/" + seq.frameName(i) + tag + ".png";
          cv::Mat drawing;
          const std::string mode_caption = runs.size() > 1 ? r.mode : "";
          if (draw) {
            fs::create_directories(fs::path(out_dir) / seq.name());
            drawing = drawDetections(frame, list, params.methods, labels, mode_caption);
            const std::string file = (fs::path(out_dir) / rel).string();
            if (!cv::imwrite(file, drawing)) throw std::runtime_error("cannot write " + file);
          }
          // Examples: alternately a correct and a missed frame of the first method, while there are.
          if (!labels.empty() && examples_per > 0) {
            const int b = rgbd::bestOf(list, params.methods.front());
            const bool ok = b >= 0 && rgbd::centreInside(list.detections[b].box, labels);
            const int want_ok = (examples_per + 1) / 2, want_miss = examples_per / 2;
            if (shown[k][ok] < (ok ? want_ok : want_miss)) {
              ++shown[k][ok];
              if (drawing.empty()) drawing = drawDetections(frame, list, params.methods, labels, mode_caption);
              rgbd::ExampleFrame e;
              e.sequence = seq.name();
              e.mode = r.mode;
              e.frame = seq.frameName(i);
              e.caption = rgbd::methodName(params.methods.front()) + (ok ? " correct" : b >= 0 ? " missed" : " found nothing");
              cv::imencode(".jpg", drawing, e.image, {cv::IMWRITE_JPEG_QUALITY, 85});
              if (draw) e.link = rel;
              examples.push_back(std::move(e));
            }
          }
        }
        ++done;
        if (progress_s > 0 && std::chrono::duration<double>(Clock::now() - last_progress).count() >= progress_s) {
          last_progress = Clock::now();
          spdlog::info("{} frame {}/{}; all: {}/{} frames ({:.0f}%), ETA {}", seq.name(), i + 1, n, done, total,
                       100.0 * done / std::max<size_t>(total, 1), eta());
        }
      }
      for (const ModeRun& r : runs)
        std::cout << seq.name() << (runs.size() > 1 ? " [" + r.mode + "]" : "") << ": " << n
                  << " frames, segmentation " << (n ? r.seg_ms / n : 0) << " ms/frame, detection "
                  << (n ? r.det_ms / n : 0) << " ms/frame\n";
      spdlog::info("{} done: {}/{} frames ({:.0f}%), elapsed {}, ETA {}", seq.name(), done, total,
                   100.0 * done / std::max<size_t>(total, 1),
                   duration(std::chrono::duration<double>(Clock::now() - start).count()), eta());
    }
    // The report shows a sequence's examples together: first mode first, then the next.
    auto order = [&](const rgbd::ExampleFrame& e) {
      size_t s = 0;
      while (s < folders.size() && folders[s].name() != e.sequence) ++s;
      return std::make_pair(s, static_cast<size_t>(std::find(modes.begin(), modes.end(), e.mode) - modes.begin()));
    };
    std::stable_sort(examples.begin(), examples.end(),
                     [&](const rgbd::ExampleFrame& a, const rgbd::ExampleFrame& b) { return order(a) < order(b); });
    rgbd::Table1 t = runs.front().table->table();
    for (const std::string& m : t.methods) t.mode[m] = runs.front().mode;
    for (size_t k = 1; k < runs.size(); ++k) {
      rgbd::Table1 other = runs[k].table->table();
      for (const std::string& m : other.methods) other.mode[m] = runs[k].mode;
      t.addRows(other, runs[k].suffix);
    }
    auto write = [&](const std::string& name, const std::string& text) {
      const std::string path = (fs::path(out_dir) / name).string();
      std::ofstream f(path);
      f << text;
      if (!f) throw std::runtime_error("cannot write " + path);
    };
    write("table1.json", t.toJson().dump(2) + "\n");
    write("table1.md", t.toMarkdown());
    write("table1.csv", t.toCsv());
    write("frames.csv", t.framesCsv());
    std::string notes = "<p>" + std::to_string(folders.size()) + " sequence(s), " + std::to_string(total) +
                        " frames; segmentation mode(s):";
    for (const ModeRun& r : runs) notes += " " + rgbd::htmlEscape(r.mode);
    notes += "; " + std::to_string(prototypes.size()) + " prototype(s); methods:";
    for (rgbd::DetectionMethod m : params.methods) notes += " " + rgbd::htmlEscape(rgbd::methodName(m));
    notes += " (the first decides a frame's best detection).</p>";
    write("report.html", rgbd::htmlReport(t, examples, title, notes));
    std::cout << t.toMarkdown();
    for (const ModeRun& r : runs) {
      const rgbd::DetectorStats& s = r.detector->stats();
      std::cout << "skipped" << (runs.size() > 1 ? " [" + r.mode + "]" : "") << ": " << s.segments_outside
                << " segment boxes outside the image, " << s.segments_too_small << " too small, "
                << s.windows_too_large << " windows larger than the frame\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rgbd-eval: " << e.what() << "\n";
    return 1;
  }
}

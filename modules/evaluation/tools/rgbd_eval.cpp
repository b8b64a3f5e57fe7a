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
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/dnn_detector/options.hpp"
#include "rgbd/drawing.hpp"
#include "rgbd/evaluation/bands.hpp"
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
                    d.score, d.raw_score, d.weight, d.template_scale, d.segment_id,
                    labels.empty() ? "" : rgbd::centreInside(d.box, labels) ? " OK" : " miss");
      text = buf;
    }
    rgbd::outlinedText(img, text, cv::Point(6, 16 + 16 * line++), 0.45, c);
  }
  if (!mode.empty()) rgbd::outlinedText(img, mode + " segmentation", cv::Point(6, img.rows - 8), 0.45, {255, 255, 255});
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
  double seg_ms = 0, det_ms = 0, net_ms = 0;
};

struct EvalOptions {
  rgbd::DetectorOptions detector;
  rgbd::FrameSegmenterOptions segmenter;
  std::string dnn_config;   ///< dnn-detector's YAML ("" = config/dnn-detector.yaml)
  std::string network;      ///< overrides its network file
  std::string out_dir, title = "rgbd-eval: Table 1";
  std::vector<std::string> sequences, modes;
  int max_frames = 0, examples_per = 2;
  double voc_iou = 0.5, progress_s = 5.0;
  bool draw = false;
};

void addEvalOptions(CLI::App& app, EvalOptions& o) {
  rgbd::addDetectorOptions(app, o.detector);
  rgbd::addFrameSegmenterOptions(app, o.segmenter);
  app.add_option("--dnn-config", o.dnn_config,
                 "dnn-detector YAML: how the network's evidence is made when the model has network terms (default "
                 "config/dnn-detector.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--network", o.network, "the network file (default: the dnn-detector YAML's, else the build's)");
  app.add_option("--out", o.out_dir, "Output folder: table1.json, table1.md, table1.csv, frames.csv, report.html (and drawings with --draw)")
      ->required();
  app.add_option("--modes", o.modes,
                 "Segmentation modes to run on the same frames, e.g. fast,paper (overrides --mode); with more than "
                 "one, the rows of a mode other than fast are named '<method> (<mode>)'")
      ->delimiter(',')
      ->check(CLI::IsMember({"fast", "paper"}));
  app.add_option("--max-frames", o.max_frames, "Frames per sequence at most (0 = all)")->capture_default_str();
  app.add_flag("--draw", o.draw, "Write OUT/<sequence>/<frame>.png with each method's best detection "
                                 "(<frame>-<mode>.png for the further modes)");
  app.add_option("--examples", o.examples_per,
                 "Example frames per sequence and mode in report.html: a correct and a missed one of the first "
                 "method alternately (0 = none)")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  app.add_option("--voc-iou", o.voc_iou, "IoU a hypothesis needs with a labelled box to be true (PASCAL VOC: 0.5)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_option("--progress-every", o.progress_s, "Seconds between progress lines on stderr (0 = only per sequence)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--title", o.title, "Title of report.html")->capture_default_str();
  app.add_option("sequences", o.sequences, "Sequence folders (SEQ/rgb.txt, depth.txt, camera.yaml, labels.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
}

// One segmenter + detector + table per mode (--modes, else --mode); a mode
// listed twice is an error.
std::vector<ModeRun> makeRuns(const EvalOptions& o, const rgbd::DetectorParams& params,
                              const std::vector<rgbd::Prototype>& prototypes) {
  const std::vector<std::string>& modes = o.modes;
  for (size_t i = 0; i < modes.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (modes[i] == modes[k]) throw std::invalid_argument("--modes lists '" + modes[i] + "' twice");
  std::vector<ModeRun> runs;
  for (const std::string& mode : modes) {
    ModeRun r;
    r.mode = mode;
    r.suffix = modes.size() > 1 && mode != "fast" ? " (" + mode + ")" : "";
    r.segmenter = std::make_unique<rgbd::FrameSegmenter>(rgbd::FrameSegmenterParams::fromConfig(
        o.segmenter.filter_config, o.segmenter.segmenter_config, mode == "paper"));
    r.detector = std::make_unique<rgbd::HogDetector>(params);
    r.detector->setPrototypes(prototypes);
    r.table = std::make_unique<rgbd::Table1Builder>(params.methods, o.voc_iou);
    runs.push_back(std::move(r));
  }
  return runs;
}

// The network's evidence, when the deciding model has network terms: made as dnn-detector makes it
// (its YAML), so the model scores it. Without the network file the evaluation runs without it.
std::unique_ptr<rgbd::dnn::EvidenceExtractor> makeEvidence(const EvalOptions& o, const rgbd::HogDetector& detector) {
  const rgbd::whitened::Scorer* scorer = detector.scorer();
  if (!scorer || !(scorer->terms() & rgbd::whitened::kNetworkTerms)) return nullptr;
  rgbd::dnn::EvidenceParams p = rgbd::loadEvidenceParams(o.dnn_config);
  if (!o.network.empty()) p.network = o.network;
  if (p.network.empty()) p.network = rgbd::dnn::defaultNetworkPath();
  if (!fs::exists(p.network)) {
    spdlog::warn("no network at {}: the network's evidence is off (whitened-hog scores without its terms)", p.network);
    return nullptr;
  }
  auto ex = std::make_unique<rgbd::dnn::EvidenceExtractor>(p);
  if (ex->features() != scorer->model().network.features)
    spdlog::warn("the network's evidence is made as '{}', the model was trained on '{}': it is not scored",
                 ex->features(), scorer->model().network.features);
  return ex;
}

size_t framesToRun(const rgbd::SequenceFolder& seq, int max_frames) {
  return max_frames > 0 ? std::min(seq.size(), static_cast<size_t>(max_frames)) : seq.size();
}

// Frames done of the total, elapsed and ETA for the progress lines.
struct Progress {
  size_t total = 0, done = 0;
  Clock::time_point start = Clock::now(), last = start;
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start).count(); }
  std::string eta() const { return done > 0 ? duration(elapsed() / done * (total - done)) : std::string("?"); }
  double percent() const { return 100.0 * done / std::max<size_t>(total, 1); }
};

// What every frame needs besides the frame: the options, the runs and the
// report's examples collected so far.
struct Evaluation {
  const EvalOptions& o;
  const rgbd::DetectorParams& params;
  std::vector<ModeRun>& runs;
  rgbd::dnn::EvidenceExtractor* evidence;  ///< the network's, when the model has network terms (else nullptr)
  std::vector<rgbd::ExampleFrame>& examples;
  rgbd::FrameAppearances& appearances;  ///< each labelled frame's first box: distance, lightness
};

// Examples: alternately a correct and a missed frame of the first method, while
// there are; shown counts them per outcome ([0] missed, [1] correct).
void maybeAddExample(const Evaluation& ev, const rgbd::SequenceFolder& seq, size_t i, const ModeRun& r,
                     const rgbd::RgbdFrame& frame, const rgbd::DetectionList& list,
                     const std::vector<cv::Rect>& labels, cv::Mat& drawing, const std::string& rel,
                     std::vector<int>& shown) {
  const std::vector<rgbd::DetectionMethod>& methods = ev.params.methods;
  const int b = rgbd::bestOf(list, methods.front());
  const bool ok = b >= 0 && rgbd::centreInside(list.detections[b].box, labels);
  const int want_ok = (ev.o.examples_per + 1) / 2, want_miss = ev.o.examples_per / 2;
  if (shown[ok] >= (ok ? want_ok : want_miss)) return;
  ++shown[ok];
  if (drawing.empty())
    drawing = drawDetections(frame, list, methods, labels, ev.runs.size() > 1 ? r.mode : "");
  rgbd::ExampleFrame e;
  e.sequence = seq.name();
  e.mode = r.mode;
  e.frame = seq.frameName(i);
  e.caption = rgbd::methodName(methods.front()) + (ok ? " correct" : b >= 0 ? " missed" : " found nothing");
  cv::imencode(".jpg", drawing, e.image, {cv::IMWRITE_JPEG_QUALITY, 85});
  if (ev.o.draw) e.link = rel;
  ev.examples.push_back(std::move(e));
}

// Frame i of seq through run k: segment, detect, score, draw (--draw), maybe an example.
void runFrame(const Evaluation& ev, const rgbd::SequenceFolder& seq, size_t i, size_t k,
              const rgbd::RgbdFrame& frame, const std::vector<cv::Rect>& labels, std::vector<int>& shown) {
  ModeRun& r = ev.runs[k];
  const auto t0 = Clock::now();
  const rgbd::Segmentation segmentation = r.segmenter->compute(frame);
  const auto t1 = Clock::now();
  std::optional<rgbd::NetworkEvidence> evidence;
  if (ev.evidence) evidence = ev.evidence->compute(frame.color, segmentation);
  const auto t2 = Clock::now();
  const rgbd::DetectionList list = r.detector->detect(frame, segmentation, evidence ? &*evidence : nullptr);
  const auto t3 = Clock::now();
  r.seg_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
  r.net_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
  r.det_ms += std::chrono::duration<double, std::milli>(t3 - t2).count();
  r.table->addFrame(list, labels, seq.timestamp(i));
  const std::string tag = k == 0 ? "" : "-" + r.mode;
  const std::string rel = seq.name() + "/" + seq.frameName(i) + tag + ".png";
  cv::Mat drawing;
  if (ev.o.draw) {
    fs::create_directories(fs::path(ev.o.out_dir) / seq.name());
    drawing = drawDetections(frame, list, ev.params.methods, labels, ev.runs.size() > 1 ? r.mode : "");
    const std::string file = (fs::path(ev.o.out_dir) / rel).string();
    if (!cv::imwrite(file, drawing)) throw std::runtime_error("cannot write " + file);
  }
  if (!labels.empty() && ev.o.examples_per > 0)
    maybeAddExample(ev, seq, i, r, frame, list, labels, drawing, rel, shown);
}

// Every frame of seq (up to --max-frames) through every run; per-sequence
// timings to stdout, progress to stderr.
void evaluateSequence(const Evaluation& ev, const rgbd::SequenceFolder& seq, Progress& progress) {
  if (!seq.hasLabels()) spdlog::warn("{}: no labels.csv; its frames cannot be scored", seq.path());
  for (ModeRun& r : ev.runs) {
    r.table->beginSequence(seq.name(), seq.hasLabels());
    r.seg_ms = r.det_ms = r.net_ms = 0;
  }
  std::vector<std::vector<int>> shown(ev.runs.size(), std::vector<int>(2, 0));  // [run][correct?]
  const size_t n = framesToRun(seq, ev.o.max_frames);
  for (size_t i = 0; i < n; ++i) {
    rgbd::RgbdFrame frame = seq.load(i);
    frame.seq = static_cast<int64_t>(i);
    frame.utime = static_cast<int64_t>(seq.timestamp(i) * 1e6);
    std::vector<cv::Rect> labels;
    for (const rgbd::BoxLabel& l : seq.labels(i)) labels.push_back(l.box);
    if (!labels.empty()) ev.appearances[{seq.name(), static_cast<int>(i)}] = rgbd::measureLabel(frame, labels.front());
    for (size_t k = 0; k < ev.runs.size(); ++k) runFrame(ev, seq, i, k, frame, labels, shown[k]);
    ++progress.done;
    if (ev.o.progress_s > 0 &&
        std::chrono::duration<double>(Clock::now() - progress.last).count() >= ev.o.progress_s) {
      progress.last = Clock::now();
      spdlog::info("{} frame {}/{}; all: {}/{} frames ({:.0f}%), ETA {}", seq.name(), i + 1, n, progress.done,
                   progress.total, progress.percent(), progress.eta());
    }
  }
  for (const ModeRun& r : ev.runs)
    std::cout << seq.name() << (ev.runs.size() > 1 ? " [" + r.mode + "]" : "") << ": " << n
              << " frames, segmentation " << (n ? r.seg_ms / n : 0) << " ms/frame, detection "
              << (n ? r.det_ms / n : 0) << " ms/frame"
              << (ev.evidence ? ", network " + std::to_string(n ? r.net_ms / n : 0) + " ms/frame" : std::string())
              << "\n";
  spdlog::info("{} done: {}/{} frames ({:.0f}%), elapsed {}, ETA {}", seq.name(), progress.done, progress.total,
               progress.percent(), duration(progress.elapsed()), progress.eta());
}

// The report shows a sequence's examples together: first mode first, then the next.
void sortExamples(std::vector<rgbd::ExampleFrame>& examples, const std::vector<rgbd::SequenceFolder>& folders,
                  const std::vector<std::string>& modes) {
  auto order = [&](const rgbd::ExampleFrame& e) {
    size_t s = 0;
    while (s < folders.size() && folders[s].name() != e.sequence) ++s;
    return std::make_pair(s, static_cast<size_t>(std::find(modes.begin(), modes.end(), e.mode) - modes.begin()));
  };
  std::stable_sort(examples.begin(), examples.end(),
                   [&](const rgbd::ExampleFrame& a, const rgbd::ExampleFrame& b) { return order(a) < order(b); });
}

// One table: the first run's rows, then each further run's with its suffix.
rgbd::Table1 mergedTable(const std::vector<ModeRun>& runs) {
  rgbd::Table1 t = runs.front().table->table();
  for (const std::string& m : t.methods) t.mode[m] = runs.front().mode;
  for (size_t k = 1; k < runs.size(); ++k) {
    rgbd::Table1 other = runs[k].table->table();
    for (const std::string& m : other.methods) other.mode[m] = runs[k].mode;
    t.addRows(other, runs[k].suffix);
  }
  return t;
}

void writeText(const std::string& out_dir, const std::string& name, const std::string& text) {
  const std::string path = (fs::path(out_dir) / name).string();
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path);
}

// table1.{json,md,csv}, frames.csv and report.html in --out.
void writeOutputs(const EvalOptions& o, const rgbd::Table1& t, const std::vector<rgbd::ExampleFrame>& examples,
                  const std::vector<ModeRun>& runs, const rgbd::DetectorParams& params, size_t n_prototypes,
                  size_t n_sequences, size_t n_frames, const rgbd::FrameAppearances& appearances) {
  const rgbd::BandEdges edges;
  const auto bands = rgbd::bandTable(t, appearances, edges);
  nlohmann::json j = t.toJson();
  j["bands"] = rgbd::bandJson(bands, t.methods, edges);
  writeText(o.out_dir, "table1.json", j.dump(2) + "\n");
  writeText(o.out_dir, "table1.md", t.toMarkdown() + rgbd::bandMarkdown(bands, t.methods, edges));
  writeText(o.out_dir, "table1.csv", t.toCsv());
  writeText(o.out_dir, "labels.csv", rgbd::appearanceCsv(appearances));
  writeText(o.out_dir, "frames.csv", t.framesCsv());
  std::string notes = "<p>" + std::to_string(n_sequences) + " sequence(s), " + std::to_string(n_frames) +
                      " frames; segmentation mode(s):";
  for (const ModeRun& r : runs) notes += " " + rgbd::htmlEscape(r.mode);
  notes += "; " + std::to_string(n_prototypes) + " prototype(s); methods:";
  for (rgbd::DetectionMethod m : params.methods) notes += " " + rgbd::htmlEscape(rgbd::methodName(m));
  notes += " (the first decides a frame's best detection).</p>";
  writeText(o.out_dir, "report.html", rgbd::htmlReport(t, examples, o.title, notes));
}

void printSkipped(const std::vector<ModeRun>& runs) {
  for (const ModeRun& r : runs) {
    const rgbd::DetectorStats& s = r.detector->stats();
    std::cout << "skipped" << (runs.size() > 1 ? " [" + r.mode + "]" : "") << ": " << s.segments_outside
              << " segment boxes outside the image, " << s.segments_too_small << " too small, "
              << s.windows_too_large << " windows larger than the frame\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-eval: the report's Table 1 (fraction of frames with a correct detection per window scheme) "
               "on labelled sequence folders (TUM layout with labels.csv); writes table1.json, table1.md, "
               "table1.csv, frames.csv (each method's best detection and its outcome per frame) and report.html "
               "(self-contained: plots and example frames inline)"};
  EvalOptions o;
  addEvalOptions(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  // Progress and warnings go to stderr: stdout carries the tables.
  spdlog::set_default_logger(spdlog::stderr_color_mt("rgbd-eval"));
  spdlog::set_pattern("[%H:%M:%S] %v");

  try {
    if (o.modes.empty()) o.modes = {o.segmenter.mode};
    const rgbd::DetectorParams params = o.detector.resolve();
    const std::vector<rgbd::Prototype> prototypes = o.detector.loadPrototypes();
    std::vector<ModeRun> runs = makeRuns(o, params, prototypes);
    const std::unique_ptr<rgbd::dnn::EvidenceExtractor> evidence = makeEvidence(o, *runs.front().detector);
    // Open every folder first: a bad one fails before a long run, and the total is known.
    std::vector<rgbd::SequenceFolder> folders;
    Progress progress;
    for (const std::string& path : o.sequences) {
      folders.push_back(rgbd::SequenceFolder::open(path));
      progress.total += framesToRun(folders.back(), o.max_frames);
    }
    fs::create_directories(o.out_dir);
    std::vector<rgbd::ExampleFrame> examples;
    rgbd::FrameAppearances appearances;
    progress.start = progress.last = Clock::now();
    const Evaluation ev{o, params, runs, evidence.get(), examples, appearances};
    for (const rgbd::SequenceFolder& seq : folders) evaluateSequence(ev, seq, progress);
    sortExamples(examples, folders, o.modes);
    const rgbd::Table1 t = mergedTable(runs);
    writeOutputs(o, t, examples, runs, params, prototypes.size(), folders.size(), progress.total, appearances);
    std::cout << t.toMarkdown() << rgbd::bandMarkdown(rgbd::bandTable(t, appearances, {}), t.methods, {});
    printSkipped(runs);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rgbd-eval: " << e.what() << "\n";
    return 1;
  }
}

// rgbd-eval: the report's Table 1 offline. For every labelled sequence folder it
// runs cloud-filter + segmenter (FrameSegmenter) and the HOG detector in one
// process, with the same libraries as the nodes, and scores the best detection
// of each window scheme per frame.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/evaluation/table1.hpp"
#include "rgbd/hog_detector/options.hpp"
#include "rgbd/segmenter/frame_segmenter.hpp"
#include "rgbd/sequence_folder.hpp"

namespace fs = std::filesystem;

namespace {

const cv::Scalar kColours[] = {{255, 64, 64}, {64, 200, 64}, {64, 128, 255}, {255, 200, 0}};  // RGB per method

// The frame with its labelled boxes (white) and each method's best detection.
cv::Mat drawDetections(const rgbd::RgbdFrame& frame, const rgbd::DetectionList& list,
                       const std::vector<rgbd::DetectionMethod>& methods, const std::vector<cv::Rect>& labels) {
  cv::Mat img = frame.color.clone();
  for (const cv::Rect& r : labels) cv::rectangle(img, r, {255, 255, 255}, 2);
  int line = 0;
  for (rgbd::DetectionMethod m : methods) {
    const int b = rgbd::bestOf(list, m);
    const cv::Scalar c = kColours[static_cast<int>(m) & 3];
    std::string text = rgbd::methodName(m) + ": none";
    if (b >= 0) {
      const rgbd::Detection& d = list.detections[b];
      cv::rectangle(img, d.box, c, 2);
      cv::circle(img, d.center(), 4, c, cv::FILLED);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s: %.3f (hog %.3f x size %.2f) s=%.1f seg %d%s", rgbd::methodName(m).c_str(),
                    d.score, d.hog_score, d.size_weight, d.prototype_scale, d.segment_id,
                    labels.empty() ? "" : rgbd::centreInside(d.box, labels) ? " OK" : " miss");
      text = buf;
    }
    const cv::Point at(6, 16 + 16 * line++);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 3, cv::LINE_AA);
    cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
  }
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-eval: the report's Table 1 (fraction of frames with a correct detection per window scheme) "
               "on labelled sequence folders (TUM layout with labels.csv)"};
  rgbd::DetectorOptions detector_options;
  rgbd::addDetectorOptions(app, detector_options);
  rgbd::FrameSegmenterOptions segmenter_options;
  rgbd::addFrameSegmenterOptions(app, segmenter_options);
  std::string out_dir;
  std::vector<std::string> sequences;
  int max_frames = 0;
  bool draw = false;
  app.add_option("--out", out_dir, "Output folder: table1.json, table1.md (and drawings with --draw)")->required();
  app.add_option("--max-frames", max_frames, "Frames per sequence at most (0 = all)")->capture_default_str();
  app.add_flag("--draw", draw, "Write OUT/<sequence>/<frame>.png with each method's best detection");
  app.add_option("sequences", sequences, "Sequence folders (SEQ/rgb.txt, depth.txt, camera.yaml, labels.csv)")
      ->required()
      ->check(CLI::ExistingDirectory);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    const rgbd::DetectorParams params = detector_options.resolve();
    rgbd::HogDetector detector(params);
    detector.setPrototypes(detector_options.loadPrototypes());
    rgbd::FrameSegmenter segmenter(segmenter_options.load());
    fs::create_directories(out_dir);
    rgbd::Table1Builder table(params.methods);
    for (const std::string& path : sequences) {
      const rgbd::SequenceFolder seq = rgbd::SequenceFolder::open(path);
      if (!seq.hasLabels()) spdlog::warn("{}: no labels.csv; its frames cannot be scored", path);
      table.beginSequence(seq.name());
      const size_t n = max_frames > 0 ? std::min(seq.size(), static_cast<size_t>(max_frames)) : seq.size();
      double seg_ms = 0, det_ms = 0;
      for (size_t i = 0; i < n; ++i) {
        rgbd::RgbdFrame frame = seq.load(i);
        frame.seq = static_cast<int64_t>(i);
        frame.utime = static_cast<int64_t>(seq.timestamp(i) * 1e6);
        const auto t0 = std::chrono::steady_clock::now();
        const rgbd::Segmentation segmentation = segmenter.compute(frame);
        const auto t1 = std::chrono::steady_clock::now();
        const rgbd::DetectionList list = detector.detect(frame, segmentation);
        const auto t2 = std::chrono::steady_clock::now();
        seg_ms += std::chrono::duration<double, std::milli>(t1 - t0).count();
        det_ms += std::chrono::duration<double, std::milli>(t2 - t1).count();
        std::vector<cv::Rect> labels;
        for (const rgbd::BoxLabel& l : seq.labels(i)) labels.push_back(l.box);
        table.addFrame(list, labels);
        if (draw) {
          const fs::path dir = fs::path(out_dir) / seq.name();
          fs::create_directories(dir);
          const std::string file = (dir / (seq.frameName(i) + ".png")).string();
          if (!cv::imwrite(file, drawDetections(frame, list, params.methods, labels)))
            throw std::runtime_error("cannot write " + file);
        }
      }
      std::cout << seq.name() << ": " << n << " frames, segmentation " << (n ? seg_ms / n : 0) << " ms/frame, detection "
                << (n ? det_ms / n : 0) << " ms/frame\n";
    }
    const rgbd::Table1 t = table.table();
    const std::string json_path = (fs::path(out_dir) / "table1.json").string();
    const std::string md_path = (fs::path(out_dir) / "table1.md").string();
    std::ofstream(json_path) << t.toJson().dump(2) << "\n";
    std::ofstream md(md_path);
    md << t.toMarkdown();
    if (!md) throw std::runtime_error("cannot write " + md_path);
    std::cout << t.toMarkdown();
    const rgbd::DetectorStats& s = detector.stats();
    std::cout << "skipped: " << s.segments_outside << " segment boxes outside the image, " << s.segments_too_small
              << " too small, " << s.windows_too_large << " windows larger than the frame\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rgbd-eval: " << e.what() << "\n";
    return 1;
  }
}

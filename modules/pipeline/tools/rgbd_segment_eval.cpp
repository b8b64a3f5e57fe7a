// rgbd-segment-eval: scores label PNGs (rgbd-segment's output) and/or methods
// run in-process against mOSD ground truth (PCD `label` field, >= 20 = object parts).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/config.hpp"
#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/drawing.hpp"
#include "rgbd/pcd_frame.hpp"
#include "rgbd/segmenter/pcl_comparators.hpp"
#include "rgbd/segmenter/segmentation_eval.hpp"

namespace fs = std::filesystem;

namespace {

struct Method {
  std::string name;
  std::unique_ptr<rgbd::FrameSegmenter> seg;
  std::string dir;
  rgbd::SegmentationScore total;
  double ms = 0;
  int frames = 0;
};

std::vector<std::string> pcdFiles(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (fs::is_directory(in)) {
      const std::vector<std::string> found = rgbd::pcdFilesIn(in);
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(in)) {
      files.push_back(in);
    } else {
      throw std::runtime_error(in + ": no such file or folder");
    }
  }
  if (files.empty()) throw std::runtime_error("no PCD files in the inputs");
  return files;
}

std::vector<Method> makeMethods(const std::vector<std::string>& methods, const std::vector<std::string>& pred_dirs,
                                const std::string& filter_config, const std::string& segmenter_config) {
  std::vector<Method> all;
  for (const auto& m : methods) {
    Method x;
    x.name = m;
    if (m == "fast" || m == "paper")
      x.seg = std::make_unique<rgbd::FrameSegmenter>(
          rgbd::FrameSegmenterParams::fromConfig(filter_config, segmenter_config, m == "paper"));
    all.push_back(std::move(x));
  }
  for (const auto& d : pred_dirs) {
    Method x;
    x.name = "dir:" + d;
    x.dir = d;
    all.push_back(std::move(x));
  }
  return all;
}

/// One method's labels for a frame; ms = CPU time of an in-process method (0 for a folder).
cv::Mat predict(Method& m, const rgbd::RgbdFrame& frame, const cv::Mat& gt, const std::string& stem, double& ms) {
  const std::clock_t t0 = std::clock();
  cv::Mat pred;
  if (m.seg) {
    pred = rgbd::fullResolutionLabels(m.seg->compute(frame), frame.depth);
  } else if (m.name == "pcl-organized") {
    pred = rgbd::pclOrganizedSegmentation(frame);
  } else if (m.name == "pcl-lccp") {
    pred = rgbd::pclLccpSegmentation(frame);
  } else {
    const std::string png = (fs::path(m.dir) / (stem + ".png")).string();
    pred = cv::imread(png, cv::IMREAD_UNCHANGED);
    if (pred.empty()) throw std::runtime_error(png + ": missing or unreadable");
    if (pred.type() != CV_16UC1 || pred.size() != gt.size())
      throw std::runtime_error(png + ": not a 16-bit label image of the frame's size");
  }
  ms = m.dir.empty() ? 1000.0 * double(std::clock() - t0) / CLOCKS_PER_SEC : 0.0;
  return pred;
}

std::string missedList(const std::vector<int>& missed) {
  std::string s;
  for (int g : missed) s += (s.empty() ? "" : ",") + std::to_string(g);
  return s.empty() ? "-" : s;
}

/// GT | method 1 | method 2 ... side by side, each labelled with its name and weighted overlap.
void writeOverlays(const std::string& path, const rgbd::RgbdFrame& frame, const cv::Mat& gt,
                   const std::vector<std::pair<std::string, cv::Mat>>& preds) {
  cv::Mat gt_only = gt.clone();
  gt_only.setTo(0, gt < 20);  // the table (1-9) is not scored
  std::vector<cv::Mat> tiles{rgbd::overlayLabelsBgr(frame.color, gt_only)};
  cv::putText(tiles[0], "ground truth", {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {255, 255, 255}, 2);
  for (const auto& [title, pred] : preds) {
    tiles.push_back(rgbd::overlayLabelsBgr(frame.color, pred));
    cv::putText(tiles.back(), title, {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {255, 255, 255}, 2);
  }
  cv::Mat out;
  cv::hconcat(tiles, out);
  if (!cv::imwrite(path, out)) throw std::runtime_error(path + ": cannot write");
}

void printTotals(const std::vector<Method>& all, size_t frames) {
  std::printf("\nTOTAL over %zu frames\n%-16s %5s %6s %9s %8s %7s %5s %6s %10s\n", frames, "method", "GT",
              "pred", "w.overlap", "meanIoU", "rec@0.5", "over", "under", "cpu ms/fr");
  for (const auto& m : all)
    std::printf("%-16s %5d %6d %9.3f %8.3f %7.3f %5d %6d %10.1f\n", m.name.c_str(), m.total.gt_segments,
                m.total.predicted_segments, m.total.weightedOverlap(), m.total.meanIou(), m.total.recall(),
                m.total.over_segmented, m.total.under_segmented, m.frames ? m.ms / m.frames : 0.0);
}

/// The summary as one JSON line (machine-readable; the table above is for people).
std::string summaryJson(const std::vector<Method>& all, size_t frames) {
  nlohmann::json j;
  j["frames"] = frames;
  for (const auto& m : all)
    j["methods"].push_back({{"method", m.name},
                            {"gt_segments", m.total.gt_segments},
                            {"predicted", m.total.predicted_segments},
                            {"weighted_overlap", m.total.weightedOverlap()},
                            {"mean_iou", m.total.meanIou()},
                            {"recall50", m.total.recall()},
                            {"over", m.total.over_segmented},
                            {"under", m.total.under_segmented},
                            {"cpu_ms_per_frame", m.frames ? m.ms / m.frames : 0.0}});
  return j.dump();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "rgbd-segment-eval: scores segmentations against mOSD ground truth: per GT segment (label >= 20) its best IoU; "
      "weighted overlap = sum |G|*bestIoU / sum |G|, recall at IoU 0.5, over-segmented GT segments (>= 2 predicted "
      "segments each covering >= 20% of it), under-segmenting predictions (covering >= 50% of each of >= 2 GT "
      "segments). Prints a row per method and frame (missed = GT labels with IoU < 0.5, ms = CPU time of "
      "filter + segment), a total table, and last a one-line JSON summary");
  std::vector<std::string> gt_inputs, pred_dirs, methods;
  std::string filter_config, segmenter_config, csv, overlays;
  bool quiet = false;
  app.add_option("ground_truth", gt_inputs, "mOSD PCD files or folders of them (e.g. ../shared/data/mosd)")->required();
  app.add_option("--pred", pred_dirs, "folders of <frame>.png label images to score (repeatable)");
  app.add_option("--method", methods, "methods to run in-process: fast, paper, pcl-organized, pcl-lccp (repeatable)")
      ->check(CLI::IsMember({"fast", "paper", "pcl-organized", "pcl-lccp"}));
  app.add_option("--filter-config", filter_config, "cloud-filter YAML for fast/paper")->check(CLI::ExistingFile);
  app.add_option("--segmenter-config", segmenter_config, "segmenter YAML for fast/paper")->check(CLI::ExistingFile);
  app.add_option("--csv", csv, "also write per-frame rows to this CSV file");
  app.add_option("--overlays", overlays,
                 "write DIR/<frame>.png: ground truth and every method's labels side by side (DIR is created)");
  app.add_flag("--quiet", quiet, "print the totals only");
  if (const int code = rgbd::parseCommandLine(app, argc, argv); code >= 0) return code;
  if (pred_dirs.empty() && methods.empty()) {
    std::cerr << "rgbd-segment-eval: give --pred DIR and/or --method NAME\n";
    return 2;
  }
  try {
    const std::vector<std::string> files = pcdFiles(gt_inputs);
    if (!overlays.empty()) fs::create_directories(overlays);
    std::vector<Method> all = makeMethods(methods, pred_dirs, filter_config, segmenter_config);
    std::ofstream csv_out;
    if (!csv.empty()) {
      csv_out.open(csv);
      if (!csv_out) throw std::runtime_error(csv + ": cannot write");
      csv_out << "method,frame,gt_segments,predicted,weighted_overlap,recall50,over,under,cpu_ms\n";
    }
    if (!quiet)
      std::printf("%-16s %-8s %4s %5s %8s %7s %5s %5s %9s  %s\n", "method", "frame", "GT", "pred", "w.overlap",
                  "rec@0.5", "over", "under", "cpu ms", "missed");
    for (const auto& file : files) {
      cv::Mat gt;
      const rgbd::RgbdFrame frame = rgbd::loadPcdFrame(file, rgbd::kKinectPcd, &gt);
      if (gt.empty()) throw std::runtime_error(file + ": no `label` field (not ground truth)");
      const std::string stem = fs::path(file).stem().string();
      std::vector<std::pair<std::string, cv::Mat>> preds;
      for (auto& m : all) {
        double ms = 0;
        const cv::Mat pred = predict(m, frame, gt, stem, ms);
        rgbd::SegmentationScore s = rgbd::scoreSegmentation(pred, gt);
        if (!quiet)
          std::printf("%-16s %-8s %4d %5d %8.3f %7.3f %5d %5d %9.1f  %s\n", m.name.c_str(), stem.c_str(),
                      s.gt_segments, s.predicted_segments, s.weightedOverlap(), s.recall(), s.over_segmented,
                      s.under_segmented, ms, missedList(s.missed).c_str());
        if (csv_out)
          csv_out << m.name << "," << stem << "," << s.gt_segments << "," << s.predicted_segments << ","
                  << s.weightedOverlap() << "," << s.recall() << "," << s.over_segmented << "," << s.under_segmented
                  << "," << ms << "\n";
        if (!overlays.empty()) {
          char title[160];
          std::snprintf(title, sizeof title, "%s WOv %.3f", m.name.c_str(), s.weightedOverlap());
          preds.emplace_back(title, pred);
        }
        s.missed.clear();  // per frame only
        m.total += s;
        m.ms += ms;
        ++m.frames;
      }
      if (!overlays.empty()) writeOverlays((fs::path(overlays) / (stem + ".png")).string(), frame, gt, preds);
    }
    printTotals(all, files.size());
    std::printf("%s\n", summaryJson(all, files.size()).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rgbd-segment-eval: " << e.what() << "\n";
    return 1;
  }
}

// rgbd-segment-eval: scores label PNGs (rgbd-segment's output) and/or methods
// run in-process against mOSD ground truth (PCD `label` field, >= 20 = object parts).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "rgbd/config.hpp"
#include "rgbd/segmenter/frame_io.hpp"
#include "rgbd/segmenter/frame_segmenter.hpp"
#include "rgbd/segmenter/pcl_comparators.hpp"
#include "rgbd/segmenter/segmentation_eval.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app(
      "rgbd-segment-eval: scores segmentations against mOSD ground truth: per GT segment (label >= 20) its best IoU; "
      "weighted overlap = sum |G|*bestIoU / sum |G|, recall at IoU 0.5, over-segmented GT segments (>= 2 predicted "
      "segments each covering >= 20% of it), under-segmenting predictions (covering >= 50% of each of >= 2 GT segments)");
  std::vector<std::string> gt_inputs, pred_dirs, methods;
  std::string filter_config, segmenter_config, csv;
  bool quiet = false;
  app.add_option("ground_truth", gt_inputs, "mOSD PCD files or folders of them (e.g. /work/shared/data/mosd)")->required();
  app.add_option("--pred", pred_dirs, "folders of <frame>.png label images to score (repeatable)");
  app.add_option("--method", methods, "methods to run in-process: fast, paper, pcl-organized, pcl-lccp (repeatable)")
      ->check(CLI::IsMember({"fast", "paper", "pcl-organized", "pcl-lccp"}));
  app.add_option("--filter-config", filter_config, "cloud-filter YAML for fast/paper")->check(CLI::ExistingFile);
  app.add_option("--segmenter-config", segmenter_config, "segmenter YAML for fast/paper")->check(CLI::ExistingFile);
  app.add_option("--csv", csv, "also write per-frame rows to this CSV file");
  app.add_flag("--quiet", quiet, "print the totals only");
  if (const int code = rgbd::parseCommandLine(app, argc, argv); code >= 0) return code;
  if (pred_dirs.empty() && methods.empty()) {
    std::cerr << "rgbd-segment-eval: give --pred DIR and/or --method NAME\n";
    return 2;
  }
  try {
    std::vector<std::string> files;
    for (const auto& in : gt_inputs) {
      if (fs::is_directory(in)) {
        std::vector<std::string> found;
        for (const auto& e : fs::directory_iterator(in))
          if (e.path().extension() == ".pcd") found.push_back(e.path().string());
        std::sort(found.begin(), found.end());
        files.insert(files.end(), found.begin(), found.end());
      } else if (fs::exists(in)) {
        files.push_back(in);
      } else {
        throw std::runtime_error(in + ": no such file or folder");
      }
    }
    if (files.empty()) throw std::runtime_error("no PCD files in the inputs");
    struct Method {
      std::string name;
      std::unique_ptr<rgbd::FrameSegmenter> seg;
      std::string dir;
      rgbd::SegmentationScore total;
      double ms = 0;
      int frames = 0;
    };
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
    std::ofstream csv_out;
    if (!csv.empty()) {
      csv_out.open(csv);
      if (!csv_out) throw std::runtime_error(csv + ": cannot write");
      csv_out << "method,frame,gt_segments,predicted,weighted_overlap,recall50,over,under,ms\n";
    }
    if (!quiet)
      std::printf("%-16s %-8s %4s %5s %8s %7s %5s %5s %9s\n", "method", "frame", "GT", "pred", "w.overlap", "rec@0.5",
                  "over", "under", "ms");
    for (const auto& file : files) {
      cv::Mat gt;
      const rgbd::RgbdFrame frame = rgbd::loadPcdFrame(file, &gt);
      if (gt.empty()) throw std::runtime_error(file + ": no `label` field (not ground truth)");
      const std::string stem = fs::path(file).stem().string();
      for (auto& m : all) {
        cv::Mat pred;
        double ms = 0;
        const auto t0 = std::chrono::steady_clock::now();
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
        if (m.dir.empty()) ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const rgbd::SegmentationScore s = rgbd::scoreSegmentation(pred, gt);
        m.total += s;
        m.ms += ms;
        ++m.frames;
        if (!quiet)
          std::printf("%-16s %-8s %4d %5d %8.3f %7.3f %5d %5d %9.1f\n", m.name.c_str(), stem.c_str(), s.gt_segments,
                      s.predicted_segments, s.weightedOverlap(), s.recall(), s.over_segmented, s.under_segmented, ms);
        if (csv_out)
          csv_out << m.name << "," << stem << "," << s.gt_segments << "," << s.predicted_segments << ","
                  << s.weightedOverlap() << "," << s.recall() << "," << s.over_segmented << "," << s.under_segmented
                  << "," << ms << "\n";
      }
    }
    std::printf("\nTOTAL over %zu frames\n%-16s %5s %6s %9s %8s %7s %5s %6s %10s\n", files.size(), "method", "GT",
                "pred", "w.overlap", "meanIoU", "rec@0.5", "over", "under", "ms/frame");
    for (const auto& m : all)
      std::printf("%-16s %5d %6d %9.3f %8.3f %7.3f %5d %6d %10.1f\n", m.name.c_str(), m.total.gt_segments,
                  m.total.predicted_segments, m.total.weightedOverlap(), m.total.meanIou(), m.total.recall(),
                  m.total.over_segmented, m.total.under_segmented, m.frames ? m.ms / m.frames : 0.0);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rgbd-segment-eval: " << e.what() << "\n";
    return 1;
  }
}

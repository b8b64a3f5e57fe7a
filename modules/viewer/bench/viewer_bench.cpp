// Speed of the viewer's pictures on the real TUM frame (640x480) with a stand-in
// segmentation (0.4 m depth bands, one segment each): run by hand, not in ctest.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/viewer/render.hpp"

using namespace rgbd;
using namespace rgbd::viewer;

namespace {

struct Scene {
  RgbdFrame frame;
  Segmentation segmentation;
  DetectionList detections;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    const std::string dir = std::string(RGBD_SHARED_DATA_DIR) + "/tum/";
    const cv::Mat bgr = cv::imread(dir + "TUM_color.png", cv::IMREAD_COLOR);
    const cv::Mat d16 = cv::imread(dir + "TUM_depth.png", cv::IMREAD_UNCHANGED);
    if (bgr.empty() || d16.empty()) {
      std::cerr << "viewer-bench: needs " << dir << "TUM_color.png and TUM_depth.png\n";
      std::exit(1);
    }
    cv::cvtColor(bgr, sc.frame.color, cv::COLOR_BGR2RGB);
    sc.frame.depth = depthToMillimetres(d16, 5000.0);
    Segmentation& seg = sc.segmentation;
    seg.labels = cv::Mat(sc.frame.depth.size(), CV_16UC1, cv::Scalar(0));
    for (int band = 0; band < 12; ++band) {
      const cv::Mat mask = (sc.frame.depth >= 400 * band + 400) & (sc.frame.depth < 400 * band + 800);
      if (cv::countNonZero(mask) == 0) continue;
      Segment s;
      s.id = band + 1;
      s.bbox = cv::boundingRect(mask);
      s.num_points = cv::countNonZero(mask);
      s.centroid = sc.frame.camera.backProject(s.bbox.x + s.bbox.width / 2.0, s.bbox.y + s.bbox.height / 2.0,
                                               0.4 * band + 0.6);
      seg.labels.setTo(cv::Scalar(s.id), mask);
      seg.segments.push_back(s);
      Detection d;
      d.segment_id = s.id;
      d.box = s.bbox;
      d.centroid = s.centroid;
      d.score = 0.1f * band;
      sc.detections.detections.push_back(d);
    }
    sc.detections.best = 0;
    return sc;
  }();
  return s;
}

void BM_Overlay(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(renderOverlay(s.frame, &s.segmentation, &s.detections));
}
BENCHMARK(BM_Overlay)->Unit(benchmark::kMillisecond);

void BM_Labels(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(renderLabels(s.segmentation, s.frame.color.size()));
}
BENCHMARK(BM_Labels)->Unit(benchmark::kMillisecond);

// Argument: point_step (1 = all 307k pixels, 2 = 77k).
void BM_CloudView(benchmark::State& state) {
  const Scene& s = scene();
  CloudViewOptions o;
  o.point_step = int(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(renderCloudView(s.frame, &s.segmentation, &s.detections, o));
}
BENCHMARK(BM_CloudView)->Arg(1)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);

void BM_Panel(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(renderPanel(s.frame, &s.segmentation, &s.detections));
}
BENCHMARK(BM_Panel)->Unit(benchmark::kMillisecond);

// Argument: PNG compression level (the node writes with 1).
void BM_PanelPng(benchmark::State& state) {
  const Scene& s = scene();
  const cv::Mat panel = toBgr(renderPanel(s.frame, &s.segmentation, &s.detections));
  std::vector<uchar> buf;
  for (auto _ : state) cv::imencode(".png", panel, buf, {cv::IMWRITE_PNG_COMPRESSION, int(state.range(0))});
  state.counters["bytes"] = double(buf.size());
}
BENCHMARK(BM_PanelPng)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

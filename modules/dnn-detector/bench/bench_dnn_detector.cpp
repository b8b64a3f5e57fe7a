// The network stage's CPU per frame: one crop through YOLOX-Nano at each input side, and the
// evidence of a real frame's segments (TUM's office, boxes of its bag-sized objects).
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/dnn_detector/segment_evidence.hpp"

namespace {

cv::Mat tumColour() {
  cv::Mat bgr = cv::imread(std::string(RGBD_SHARED_DATA_DIR) + "/tum/TUM_color.png"), rgb;
  if (bgr.empty()) bgr = cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 120, 150));
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

void BM_Crop(benchmark::State& state) {
  rgbd::dnn::CocoNetwork net({rgbd::dnn::defaultNetworkPath(), 1});
  const cv::Mat crop = tumColour()(cv::Rect(200, 150, 160, 160)).clone();
  const int side = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(net.run({crop}, cv::Size(side, side)));
  state.SetLabel("one crop at " + std::to_string(side) + "x" + std::to_string(side));
}
BENCHMARK(BM_Crop)->Arg(96)->Arg(128)->Arg(160)->Unit(benchmark::kMillisecond);

void BM_WholeFrame(benchmark::State& state) {
  rgbd::dnn::CocoNetwork net({rgbd::dnn::defaultNetworkPath(), 1});
  const cv::Mat frame = tumColour();
  for (auto _ : state) benchmark::DoNotOptimize(net.run({frame}, cv::Size(640, 480)));
  state.SetLabel("640x480, the whole frame");
}
BENCHMARK(BM_WholeFrame)->Unit(benchmark::kMillisecond);

// The stage's work for a frame of n segments (default parameters: crops of 128, batches of 4).
void BM_Evidence(benchmark::State& state) {
  rgbd::dnn::EvidenceExtractor extractor({});
  const cv::Mat frame = tumColour();
  rgbd::Segmentation seg;
  const int n = static_cast<int>(state.range(0));
  for (int i = 0; i < n; ++i) {
    rgbd::Segment s;
    s.id = i + 1;
    s.num_points = 500;
    s.bbox = cv::Rect(20 + (i % 6) * 100, 40 + (i / 6) * 150, 40 + 10 * (i % 4), 60 + 10 * (i % 3));
    s.extent = {0.3f, 0.2f, 0.1f};
    seg.segments.push_back(s);
  }
  for (auto _ : state) benchmark::DoNotOptimize(extractor.compute(frame, seg));
  state.SetLabel(std::to_string(n) + " segments");
}
BENCHMARK(BM_Evidence)->Arg(4)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

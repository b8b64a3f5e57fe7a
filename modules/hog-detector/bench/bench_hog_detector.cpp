// Speed of the HOG and of the window schemes, next to cv::HOGDescriptor.
// Run: build-*/bin/bench_hog_detector [--benchmark_filter=...]
// Uses the TUM frame and the backpack photo of the shared data when present
// (RGBD_SHARED_DATA or the build's shared data folder), else synthetic images.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <random>

#include "rgbd/hog_detector/detector.hpp"
#include "rgbd/hog_detector/hog.hpp"

namespace {

std::string shared(const std::string& rel) {
  const char* env = std::getenv("RGBD_SHARED_DATA");
  const std::string dir = env ? env : RGBD_SHARED_DATA_DIR;
  const std::string path = dir + "/" + rel;
  return std::filesystem::exists(path) ? path : "";
}

cv::Mat syntheticImage(cv::Size size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> c(0, 255), x(0, size.width - 1), y(0, size.height - 1);
  cv::Mat img(size, CV_8UC3, cv::Scalar(c(rng), c(rng), c(rng)));
  for (int i = 0; i < 200; ++i)
    cv::rectangle(img, cv::Rect(x(rng), y(rng), 5 + x(rng) / 8, 5 + y(rng) / 8), cv::Scalar(c(rng), c(rng), c(rng)),
                  cv::FILLED);
  return img;
}

const cv::Mat& frame() {
  static const cv::Mat img = [] {
    const std::string p = shared("tum/TUM_color.png");
    cv::Mat m;
    if (!p.empty()) cv::cvtColor(cv::imread(p, cv::IMREAD_COLOR), m, cv::COLOR_BGR2RGB);
    if (m.empty() || m.size() != cv::Size(640, 480)) m = syntheticImage({640, 480}, 1);
    return m;
  }();
  return img;
}

rgbd::Prototype prototype() {
  const std::string p = shared("prototypes/imagenet_backpack.jpg");
  if (!p.empty()) return rgbd::loadPrototype(p);
  rgbd::Prototype proto;
  proto.name = "synthetic";
  proto.image = syntheticImage({225, 300}, 2);
  return proto;
}

cv::HOGDescriptor cvHog(cv::Size win) {
  return cv::HOGDescriptor(win, {16, 16}, {8, 8}, {8, 8}, 9, 1, -1, cv::HOGDescriptor::L2Hys, 0.2, false,
                           cv::HOGDescriptor::DEFAULT_NLEVELS, false);
}

// --- HOG extraction: the 79x59 blocks of a 640x480 frame -------------------

void BM_Hog_Ours_OpenCvWeighting(benchmark::State& state) {
  rgbd::hog::HogExtractor ex;
  for (auto _ : state) benchmark::DoNotOptimize(ex.compute(frame()));
}
BENCHMARK(BM_Hog_Ours_OpenCvWeighting)->Unit(benchmark::kMillisecond);

void BM_Hog_Ours_CellShared(benchmark::State& state) {
  rgbd::hog::HogParams p;
  p.weighting = rgbd::hog::Weighting::kCellShared;
  rgbd::hog::HogExtractor ex(p);
  for (auto _ : state) benchmark::DoNotOptimize(ex.compute(frame()));
}
BENCHMARK(BM_Hog_Ours_CellShared)->Unit(benchmark::kMillisecond);

// cv::HOGDescriptor::compute with one window = the whole frame: the same 79x59 blocks.
void BM_Hog_Cv_SameBlocks(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::HOGDescriptor hog = cvHog({640, 480});
  std::vector<float> d;
  for (auto _ : state) {
    hog.compute(frame(), d, {8, 8}, {0, 0}, {cv::Point(0, 0)});
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_Hog_Cv_SameBlocks)->Unit(benchmark::kMillisecond);

// For reference: dense 64x128 windows at stride 8 (copies every window's descriptor).
void BM_Hog_Cv_Dense64x128(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::HOGDescriptor hog = cvHog({64, 128});
  std::vector<float> d;
  for (auto _ : state) {
    hog.compute(frame(), d, {8, 8}, {0, 0});
    benchmark::DoNotOptimize(d.data());
  }
}
BENCHMARK(BM_Hog_Cv_Dense64x128)->Unit(benchmark::kMillisecond);

// --- The detector -------------------------------------------------------------

rgbd::Segmentation segments(int n, int min_side = 30, int max_side = 200) {
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> side(min_side, max_side), px(0, 639), py(0, 479);
  std::uniform_real_distribution<float> radius(0.05f, 0.5f);
  rgbd::Segmentation s;
  for (int i = 0; i < n; ++i) {
    rgbd::Segment seg;
    seg.id = i + 1;
    const int w = side(rng), h = side(rng);
    seg.bbox = cv::Rect(std::min(px(rng), 640 - w), std::min(py(rng), 480 - h), w, h);
    seg.radius = radius(rng);
    seg.extent = Eigen::Vector3f(0.3f, 0.2f, 0.1f);
    seg.support_height = 0.2f;
    s.segments.push_back(seg);
  }
  // A label image (step 2, as the fast segmenter's) so the colour term has pixels to read.
  s.label_step = 2;
  s.labels = cv::Mat::zeros(240, 320, CV_16UC1);
  for (const rgbd::Segment& seg : s.segments)
    s.labels(cv::Rect(seg.bbox.x / 2, seg.bbox.y / 2, seg.bbox.width / 2, seg.bbox.height / 2)).setTo(seg.id);
  return s;
}

void runDetector(benchmark::State& state, std::vector<rgbd::DetectionMethod> methods, int n_segments,
                 int min_side = 30, int max_side = 200) {
  rgbd::DetectorParams params;
  params.methods = std::move(methods);
  rgbd::HogDetector detector(params);  // whitened-hog: the default model the build trained
  detector.setPrototypes({prototype()});
  const rgbd::Segmentation seg = segments(n_segments, min_side, max_side);
  for (auto _ : state) benchmark::DoNotOptimize(detector.detect(frame(), seg));
  state.counters["segments"] = n_segments;
}

// Multi-scale sliding window over a frame's segments (the frame's block grid included).
void BM_Detector_MultiScale(benchmark::State& state) {
  runDetector(state, {rgbd::DetectionMethod::kMultiScale}, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Detector_MultiScale)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->DisplayAggregatesOnly(true);

// Worst case: segments as large as the windows or larger (150-400 px), so windows really slide.
void BM_Detector_MultiScale_LargeSegments(benchmark::State& state) {
  runDetector(state, {rgbd::DetectionMethod::kMultiScale}, static_cast<int>(state.range(0)), 150, 400);
}
BENCHMARK(BM_Detector_MultiScale_LargeSegments)->Arg(5)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)
    ->Repetitions(5)->DisplayAggregatesOnly(true);

void BM_Detector_SingleScale(benchmark::State& state) {
  runDetector(state, {rgbd::DetectionMethod::kSingleScale}, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Detector_SingleScale)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_Detector_TargetScaling(benchmark::State& state) {
  runDetector(state, {rgbd::DetectionMethod::kTargetScaling}, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Detector_TargetScaling)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_Detector_AllFour(benchmark::State& state) { runDetector(state, rgbd::allMethods(), static_cast<int>(state.range(0))); }
BENCHMARK(BM_Detector_AllFour)->Arg(20)->Unit(benchmark::kMillisecond);

// The node's default: whitened-hog with every term (HOG, shape, colour) over a frame's segments: each box resized
// to the canonical window at 2 box scales, 6 templates; the default model of the build.
void BM_Detector_WhitenedHog(benchmark::State& state) {
  runDetector(state, {rgbd::DetectionMethod::kWhitenedHog}, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Detector_WhitenedHog)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->DisplayAggregatesOnly(true);

// whitened-hog deciding, multi-scale beside it (the node's default until session 13).
void BM_Detector_WhitenedHogAndMultiScale(benchmark::State& state) {
  runDetector(state, {rgbd::DetectionMethod::kWhitenedHog, rgbd::DetectionMethod::kMultiScale},
              static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Detector_WhitenedHogAndMultiScale)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond)->Repetitions(5)
    ->DisplayAggregatesOnly(true);

// All five methods, 20 segments.
void BM_Detector_AllFive(benchmark::State& state) {
  std::vector<rgbd::DetectionMethod> all = rgbd::allMethods();
  all.insert(all.begin(), rgbd::DetectionMethod::kWhitenedHog);
  runDetector(state, all, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Detector_AllFive)->Arg(20)->Unit(benchmark::kMillisecond);

// Image-only baseline: the prototype (longer side 300) at scales 0.4..1.0 over the whole frame.
void BM_Detector_ImageOnly(benchmark::State& state) { runDetector(state, {rgbd::DetectionMethod::kImageOnly}, 0); }
BENCHMARK(BM_Detector_ImageOnly)->Unit(benchmark::kMillisecond);

// cv::HOGDescriptor::detectMultiScale (people SVM, 64x128 window) over the same
// object sizes: the image first scaled so 64x128 covers our smallest window
// (0.4 x 300 = 120 px high), then 7 levels up to our largest (300 px high).
void BM_Cv_DetectMultiScale_SimilarScales(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::HOGDescriptor hog = cvHog({64, 128});
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  hog.nlevels = 7;
  const double first = 128.0 / 120.0, last = 128.0 / 300.0;
  const double step = std::pow(first / last, 1.0 / 6.0);
  cv::Mat scaled;
  std::vector<cv::Rect> found;
  for (auto _ : state) {
    cv::resize(frame(), scaled, cv::Size(), first, first, cv::INTER_LINEAR);
    hog.detectMultiScale(scaled, found, 0.0, {8, 8}, {0, 0}, step, 2.0, false);
    benchmark::DoNotOptimize(found.data());
  }
}
BENCHMARK(BM_Cv_DetectMultiScale_SimilarScales)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();

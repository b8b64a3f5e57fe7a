// Per-frame cost of the segmentation pipeline on the real mOSD frames (640x480
// Kinect): fast filter, fast segmenter, both, the paper path, and PCL's
// comparators; and the fast filter on rgbd-bench's own source, the generated
// seg09-floor (depth to 8 m: the depth-adaptive windows at their widest), and the
// fast segmenter on its clouds.
// Single-threaded. Run: build/bin/segment-bench [--benchmark_filter=Fast]
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "rgbd/pipeline/frame_segmenter.hpp"
#include "rgbd/pcd_frame.hpp"
#include "rgbd/segmenter/pcl_comparators.hpp"
#include "rgbd/synth/generator.hpp"

namespace {

const std::vector<rgbd::RgbdFrame>& frames() {
  static std::vector<rgbd::RgbdFrame> f = [] {
    std::vector<rgbd::RgbdFrame> out;
    const char* env = std::getenv("RGBD_SHARED_DATA");
    const std::filesystem::path dir = std::filesystem::path(env ? env : RGBD_SHARED_DATA_DIR) / "mosd";
    if (!std::filesystem::is_directory(dir)) return out;
    for (const std::string& pcd : rgbd::pcdFilesIn(dir.string())) out.push_back(rgbd::loadPcdFrame(pcd, rgbd::kKinectPcd));
    return out;
  }();
  return f;
}

rgbd::FrameSegmenterParams params(bool paper) { return rgbd::FrameSegmenterParams::fromConfig("", "", paper); }

bool haveFrames(benchmark::State& state) {
  if (frames().empty()) {
    state.SkipWithError("no mOSD frames (shared data absent)");
    return false;
  }
  return true;
}

void BM_FastFilter(benchmark::State& state) {
  if (!haveFrames(state)) return;
  rgbd::CloudFilter filter(params(false).filter);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(filter.compute(frames()[i++ % frames().size()]));
}

// rgbd-bench's default source: 8 frames of seg09-floor at seed 1.
const std::vector<rgbd::RgbdFrame>& generatedFloor() {
  static const std::vector<rgbd::RgbdFrame> floor = [] {
    rgbd::synth::SequenceSpec spec = rgbd::synth::preset("seg09-floor");
    spec.frames = 8;
    const rgbd::synth::SequenceGenerator gen(spec, 1);
    std::vector<rgbd::RgbdFrame> out;
    for (int i = 0; i < gen.size(); ++i) out.push_back(gen.render(i).frame);
    return out;
  }();
  return floor;
}

void BM_FastFilterGeneratedFloor(benchmark::State& state) {
  rgbd::CloudFilter filter(params(false).filter);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(filter.compute(generatedFloor()[i++ % generatedFloor().size()]));
}

// The fast segmenter alone, over the filtered clouds of `frames`.
void segmentLoop(benchmark::State& state, const std::vector<rgbd::RgbdFrame>& frames) {
  const auto p = params(false);
  rgbd::CloudFilter filter(p.filter);
  std::vector<rgbd::FilteredCloud> clouds;
  for (const auto& f : frames) clouds.push_back(filter.compute(f));
  rgbd::Segmenter seg(p.segmenter);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(seg.compute(clouds[i++ % clouds.size()]));
}

// The generated floor's clouds: a floor and walls for plane removal.
void BM_FastSegmentGeneratedFloor(benchmark::State& state) { segmentLoop(state, generatedFloor()); }

void BM_FastSegment(benchmark::State& state) {
  if (haveFrames(state)) segmentLoop(state, frames());
}

void BM_FastTotal(benchmark::State& state) {
  if (!haveFrames(state)) return;
  rgbd::FrameSegmenter seg(params(false));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(seg.compute(frames()[i++ % frames().size()]));
}

void BM_PaperTotal(benchmark::State& state) {
  if (!haveFrames(state)) return;
  rgbd::FrameSegmenter seg(params(true));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(seg.compute(frames()[i++ % frames().size()]));
}

void BM_PclOrganized(benchmark::State& state) {
  if (!haveFrames(state)) return;
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(rgbd::pclOrganizedSegmentation(frames()[i++ % frames().size()]));
}

void BM_PclLccp(benchmark::State& state) {
  if (!haveFrames(state)) return;
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(rgbd::pclLccpSegmentation(frames()[i++ % frames().size()]));
}

}  // namespace

// 16 iterations = every frame once; repetitions give the median.
BENCHMARK(BM_FastFilter)->Unit(benchmark::kMillisecond)->Iterations(64)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_FastFilterGeneratedFloor)->Unit(benchmark::kMillisecond)->Iterations(64)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_FastSegmentGeneratedFloor)->Unit(benchmark::kMillisecond)->Iterations(64)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_FastSegment)->Unit(benchmark::kMillisecond)->Iterations(64)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_FastTotal)->Unit(benchmark::kMillisecond)->Iterations(64)->Repetitions(5)->ReportAggregatesOnly();
BENCHMARK(BM_PaperTotal)->Unit(benchmark::kMillisecond)->Iterations(16)->Repetitions(1);
BENCHMARK(BM_PclOrganized)->Unit(benchmark::kMillisecond)->Iterations(16)->Repetitions(3)->ReportAggregatesOnly();
BENCHMARK(BM_PclLccp)->Unit(benchmark::kMillisecond)->Iterations(16)->Repetitions(1);
BENCHMARK_MAIN();

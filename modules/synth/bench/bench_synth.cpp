// Generation time of one 640x480 frame (target: under 20 ms on one core).
#include <benchmark/benchmark.h>
#include <sched.h>

#include <opencv2/core.hpp>

#include "rgbd/synth/generator.hpp"

namespace {

void BM_RenderFrame(benchmark::State& state, const char* preset) {
  cv::setNumThreads(1);  // one core: OpenCV's blur would otherwise use a thread pool
  rgbd::synth::SequenceGenerator gen(rgbd::synth::preset(preset), 1);
  int i = 0;
  for (auto _ : state) {
    auto f = gen.render(i);
    benchmark::DoNotOptimize(f.frame.depth.data);
    i = (i + 1) % gen.size();
  }
  // This machine's vCPUs run at different speeds (modules/synth/README.md, "Measured"): say
  // which one the frames were rendered on.
  state.counters["cpu"] = sched_getcpu();
}

void BM_BuildScene(benchmark::State& state) {
  for (auto _ : state) {
    rgbd::synth::SequenceGenerator gen(rgbd::synth::preset("seg13-empty"), 1);
    benchmark::DoNotOptimize(gen.size());
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_RenderFrame, seg01_far, "seg01-far")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, seg09_floor, "seg09-floor")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFrame, seg13_empty, "seg13-empty")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BuildScene)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

// Encode/decode cost of a 640x480 frame (common's encodeFrame/decodeFrame) on the
// real TUM frame: JPEG colour at a few qualities, zlib depth at a few levels.
// Counters: bytes per encoded frame. Not run by ctest.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_t.hpp"

namespace {

const rgbd::RgbdFrame& tumFrame() {
  static rgbd::RgbdFrame frame = [] {
    const char* env = std::getenv("RGBD_SHARED_DATA");
    const std::string dir = env ? env : RGBD_SHARED_DATA_DIR;
    rgbd::RgbdFrame f;
    cv::Mat bgr = cv::imread(dir + "/tum/TUM_color.png", cv::IMREAD_COLOR);
    cv::Mat depth = cv::imread(dir + "/tum/TUM_depth.png", cv::IMREAD_ANYDEPTH);
    if (bgr.empty() || depth.empty()) {
      std::fprintf(stderr, "bench: the TUM frame is absent from %s/tum\n", dir.c_str());
      std::exit(1);
    }
    cv::cvtColor(bgr, f.color, cv::COLOR_BGR2RGB);
    f.depth = rgbd::depthToMillimetres(depth, 5000.0);
    return f;
  }();
  return frame;
}

rgbd::FrameEncoding colourOnly(int quality) {
  rgbd::FrameEncoding e;
  e.color = quality > 0 ? rgbd::ColorEncoding::kJpeg : rgbd::ColorEncoding::kRaw;
  e.jpeg_quality = quality > 0 ? quality : 90;
  e.depth = rgbd::DepthEncoding::kRaw;
  return e;
}

rgbd::FrameEncoding depthOnly(int level) {
  rgbd::FrameEncoding e;
  e.color = rgbd::ColorEncoding::kRaw;
  e.depth = level >= 0 ? rgbd::DepthEncoding::kZlib : rgbd::DepthEncoding::kRaw;
  e.zlib_level = level >= 0 ? level : 1;
  return e;
}

void BM_JpegEncode(benchmark::State& state) {
  const auto enc = colourOnly(static_cast<int>(state.range(0)));
  rgbd::frame_t msg;
  for (auto _ : state) benchmark::DoNotOptimize(msg = rgbd::encodeFrame(tumFrame(), enc));
  state.counters["colour_bytes"] = msg.color_size;
}
void BM_JpegDecode(benchmark::State& state) {
  const rgbd::frame_t msg = rgbd::encodeFrame(tumFrame(), colourOnly(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(rgbd::decodeFrame(msg));
  state.counters["colour_bytes"] = msg.color_size;
}
void BM_ZlibEncode(benchmark::State& state) {
  const auto enc = depthOnly(static_cast<int>(state.range(0)));
  rgbd::frame_t msg;
  for (auto _ : state) benchmark::DoNotOptimize(msg = rgbd::encodeFrame(tumFrame(), enc));
  state.counters["depth_bytes"] = msg.depth_size;
}
void BM_ZlibDecode(benchmark::State& state) {
  const rgbd::frame_t msg = rgbd::encodeFrame(tumFrame(), depthOnly(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(rgbd::decodeFrame(msg));
  state.counters["depth_bytes"] = msg.depth_size;
}
rgbd::FrameEncoding zstdOnly(int level) {
  rgbd::FrameEncoding e;
  e.color = rgbd::ColorEncoding::kRaw;
  e.depth = rgbd::DepthEncoding::kZstd;
  e.zstd_level = level;
  return e;
}
void BM_ZstdEncode(benchmark::State& state) {
  const auto enc = zstdOnly(static_cast<int>(state.range(0)));
  rgbd::frame_t msg;
  for (auto _ : state) benchmark::DoNotOptimize(msg = rgbd::encodeFrame(tumFrame(), enc));
  state.counters["depth_bytes"] = msg.depth_size;
}
void BM_ZstdDecode(benchmark::State& state) {
  const rgbd::frame_t msg = rgbd::encodeFrame(tumFrame(), zstdOnly(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(rgbd::decodeFrame(msg));
  state.counters["depth_bytes"] = msg.depth_size;
}

// The node's default (JPEG 90 + zstd 1) as one message, and the raw baseline.
void BM_DefaultFrame(benchmark::State& state) {
  rgbd::FrameEncoding e;
  if (state.range(0) == 0) {
    e.color = rgbd::ColorEncoding::kRaw;
    e.depth = rgbd::DepthEncoding::kRaw;
  }
  rgbd::frame_t msg;
  for (auto _ : state) {
    msg = rgbd::encodeFrame(tumFrame(), e);
    benchmark::DoNotOptimize(rgbd::decodeFrame(msg));
  }
  state.counters["message_bytes"] = msg.getEncodedSize();
}

}  // namespace

// Argument 0 = raw (no compression), for the baseline.
BENCHMARK(BM_JpegEncode)->Arg(0)->Arg(50)->Arg(75)->Arg(90)->Arg(95)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JpegDecode)->Arg(0)->Arg(50)->Arg(75)->Arg(90)->Arg(95)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZlibEncode)->Arg(-1)->Arg(1)->Arg(3)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZlibDecode)->Arg(-1)->Arg(1)->Arg(3)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZstdEncode)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ZstdDecode)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DefaultFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

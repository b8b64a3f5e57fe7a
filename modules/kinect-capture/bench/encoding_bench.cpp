// Encode/decode cost of a 640x480 frame (common's encodeFrame/decodeFrame) on the
// real TUM frame: JPEG colour at a few qualities, zlib and zstd depth at a few levels.
// Counters: bytes per encoded frame. Not run by ctest. The heap is kept as the nodes keep
// theirs (rgbd::keepFreedMemory): without it zstd 3 measured 4-6 ms of page faults, not 1.1.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"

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

rgbd::FrameEncoding colourOnly(int quality) {  // 0 = raw
  rgbd::FrameEncoding e;
  e.color = quality > 0 ? rgbd::ColorEncoding::kJpeg : rgbd::ColorEncoding::kRaw;
  e.jpeg_quality = quality > 0 ? quality : 90;
  e.depth = rgbd::DepthEncoding::kRaw;
  return e;
}
rgbd::FrameEncoding zlibOnly(int level) {  // -1 = raw
  rgbd::FrameEncoding e;
  e.color = rgbd::ColorEncoding::kRaw;
  e.depth = level >= 0 ? rgbd::DepthEncoding::kZlib : rgbd::DepthEncoding::kRaw;
  e.zlib_level = level >= 0 ? level : 1;
  return e;
}
rgbd::FrameEncoding zstdOnly(int level) {
  rgbd::FrameEncoding e;
  e.color = rgbd::ColorEncoding::kRaw;
  e.depth = rgbd::DepthEncoding::kZstd;
  e.zstd_level = level;
  return e;
}

// The TUM frame encoded (or decoded) with `enc`; the counter is the encoded colour or depth size.
void encodeLoop(benchmark::State& state, const rgbd::FrameEncoding& enc, bool count_colour) {
  rgbd::frame_t msg;
  for (auto _ : state) benchmark::DoNotOptimize(msg = rgbd::encodeFrame(tumFrame(), enc));
  state.counters[count_colour ? "colour_bytes" : "depth_bytes"] = count_colour ? msg.color_size : msg.depth_size;
}
void decodeLoop(benchmark::State& state, const rgbd::FrameEncoding& enc, bool count_colour) {
  const rgbd::frame_t msg = rgbd::encodeFrame(tumFrame(), enc);
  for (auto _ : state) benchmark::DoNotOptimize(rgbd::decodeFrame(msg));
  state.counters[count_colour ? "colour_bytes" : "depth_bytes"] = count_colour ? msg.color_size : msg.depth_size;
}
int arg(const benchmark::State& state) { return static_cast<int>(state.range(0)); }

void BM_JpegEncode(benchmark::State& s) { encodeLoop(s, colourOnly(arg(s)), true); }
void BM_JpegDecode(benchmark::State& s) { decodeLoop(s, colourOnly(arg(s)), true); }
void BM_ZlibEncode(benchmark::State& s) { encodeLoop(s, zlibOnly(arg(s)), false); }
void BM_ZlibDecode(benchmark::State& s) { decodeLoop(s, zlibOnly(arg(s)), false); }
void BM_ZstdEncode(benchmark::State& s) { encodeLoop(s, zstdOnly(arg(s)), false); }
void BM_ZstdDecode(benchmark::State& s) { decodeLoop(s, zstdOnly(arg(s)), false); }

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

int main(int argc, char** argv) {
  rgbd::keepFreedMemory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// rgbd-test-publisher: publishes the project's messages for tests and demos:
// N frames of a test pattern at a rate, one good message of every type,
// malformed variants of every type (truncated, wrong sizes, unknown enums), or
// a flood of random bytes and valid-looking but inconsistent messages on every
// channel (each checked here to fail decodeAndValidate before it is sent).
#include <chrono>
#include <cstring>
#include <map>
#include <cmath>
#include <iostream>
#include <random>
#include <thread>

#include "rgbd/config.hpp"
#include "rgbd/label_codec.hpp"
#include "rgbd/lcm_node.hpp"
#include "test_messages.hpp"
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace rgbd;

namespace {

template <class T>
std::vector<uint8_t> encode(const T& msg) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

template <class T>
void publishMalformed(lcm::LCM& lcm, const std::string& channel, T msg, const std::function<void(T&)>& wrong_size,
                      const std::function<void(T&)>& unknown_enum, int& sent) {
  std::vector<uint8_t> truncated = encode(msg);
  truncated.resize(truncated.size() / 2);
  lcm.publish(channel, truncated.data(), static_cast<unsigned>(truncated.size()));
  T a = msg;
  wrong_size(a);
  lcm.publish(channel, &a);
  T b = msg;
  unknown_enum(b);
  lcm.publish(channel, &b);
  sent += 3;
}

// Valid messages made inconsistent one rule at a time: each breaks one check of
// common/src/message_validation.cpp while every other field stays plausible.
template <class T>
using Mutators = std::vector<std::function<void(T&)>>;

Mutators<frame_t> frameMutators() {
  const float nan = std::nanf("");
  return {[](frame_t& m) { m.width += 1; },                  // raw colour size disagrees with width x height
          [](frame_t& m) { m.height -= 1; },
          [](frame_t& m) { m.depth_encoding = 7; },
          [](frame_t& m) { m.color_encoding = 9; },
          [](frame_t& m) { m.seq = -1; },
          [](frame_t& m) { m.utime = -5; },
          [](frame_t& m) { m.camera.fx = 0; },
          [nan](frame_t& m) { m.camera.cy = nan; },
          [](frame_t& m) { m.color_encoding = frame_t::COLOR_JPEG; },  // raw bytes labelled JPEG
          [](frame_t& m) { m.width = 0; },
          [](frame_t& m) { m.height = 100000; },
          [](frame_t& m) {  // zlib depth of one byte
            m.depth_encoding = frame_t::DEPTH_U16_MM_ZLIB;
            m.depth_data.resize(1);
            m.depth_size = 1;
          },
          [](frame_t& m) {  // zstd depth that is no Zstandard frame
            m.depth_encoding = frame_t::DEPTH_U16_MM_ZSTD;
            m.depth_data.assign(16, 0xAB);
            m.depth_size = 16;
          }};
}

Mutators<point_cloud_t> cloudMutators() {
  const float nan = std::nanf(""), inf = INFINITY;
  return {[](point_cloud_t& m) { m.width += 1; },
          [](point_cloud_t& m) { m.filter_mode = 9; },
          [](point_cloud_t& m) {  // normals for some points only
            m.num_normals = 5;
            m.normal_x.resize(5);
            m.normal_y.resize(5);
            m.normal_z.resize(5);
          },
          [](point_cloud_t& m) { m.grid_step = 0; },  // organized without a grid step
          [](point_cloud_t& m) { m.frame_width = 640; },  // grid does not match the frame
          [nan](point_cloud_t& m) {  // unorganized with a NaN point
            m.width = m.num_points;
            m.height = 1;
            m.grid_step = 0;
            m.z[0] = nan;
            m.z[5] = 1.0f;
          },
          [inf](point_cloud_t& m) { m.x[3] = inf; },
          [](point_cloud_t& m) { m.rgb[2] = static_cast<int32_t>(0xff102030u); },
          [](point_cloud_t& m) { m.normal_z[4] = -2.0f; },
          [](point_cloud_t& m) { m.seq = -7; },
          [](point_cloud_t& m) { m.height = -6; }};
}

Mutators<segment_list_t> segmentMutators() {
  return {[](segment_list_t& m) { m.label_width = 3; },
          [](segment_list_t& m) { m.label_encoding = 5; },
          [](segment_list_t& m) { m.label_step = 0; },
          [](segment_list_t& m) { m.segments[1].id = m.segments[0].id; },  // an id twice
          [](segment_list_t& m) { m.segments[0].id = 0; },
          [](segment_list_t& m) { m.segments[0].bbox_x = m.frame_width; },  // box outside the frame
          [](segment_list_t& m) { m.segments[1].bbox_width = 0; },
          [](segment_list_t& m) { m.segment_mode = 9; },
          [](segment_list_t& m) { m.seq = -2; },
          [](segment_list_t& m) { m.frame_width = 0; },
          [](segment_list_t& m) {  // a label value that is no segment's id
            // Through the codec: the labels may be zlib-compressed (writing into the raw
            // layout overran the compressed buffer: ASan, heap-buffer-overflow).
            cv::Mat labels = decodeLabels(m);
            labels.at<uint16_t>(5, 3) = 9;
            encodeLabels(labels, m.label_step, 1, m);
          }};
}

Mutators<detection_list_t> detectionMutators() {
  const float nan = std::nanf("");
  return {[](detection_list_t& m) { m.best = m.num_detections; },
          [](detection_list_t& m) { m.best = -2; },
          [](detection_list_t& m) { m.detections[0].method = 42; },
          [nan](detection_list_t& m) { m.detections[1].score = nan; },
          [](detection_list_t& m) { m.seq = -1; }};
}

Mutators<status_t> statusMutators() {
  const float nan = std::nanf("");
  return {[](status_t& m) { m.received = -3; },
          [](status_t& m) { m.state = 11; },
          [](status_t& m) { m.module = ""; },
          [nan](status_t& m) { m.input_hz = nan; },
          [](status_t& m) { m.latency_ms = -1; },
          [](status_t& m) { m.rejected = -1; }};
}

/// One flood message for a channel of type T: random bytes, random bytes behind
/// T's fingerprint, or a valid message broken by one mutator. Never a valid T.
template <class T>
std::vector<uint8_t> floodMessage(const T& good, const Mutators<T>& mutators, int i, std::mt19937& rng) {
  for (;;) {
    std::vector<uint8_t> buf;
    const int kind = i % 3;
    if (kind == 2) {
      T m = good;
      mutators[static_cast<size_t>(i / 3) % mutators.size()](m);
      buf = encode(m);
    } else {
      // Mostly small; one in 16 a multi-fragment message of up to 200 kB.
      const size_t n = (rng() % 16 == 0) ? rng() % 200000 : rng() % 2048;
      buf.resize(n);
      for (auto& b : buf) b = static_cast<uint8_t>(rng());
      if (kind == 1 && n >= 8) {
        const uint64_t h = static_cast<uint64_t>(T::getHash());
        for (int k = 0; k < 8; ++k) buf[k] = static_cast<uint8_t>(h >> (56 - 8 * k));
      }
    }
    T check;
    if (!decodeAndValidate(buf.data(), buf.size(), check).empty()) return buf;
    ++i;  // valid by chance (or a mutator that broke nothing): try the next one
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-test-publisher: publishes test frames and good or malformed messages of every rgbd type"};
  std::string url, channel = kFrameChannel, mode = "frames", color = "raw", depth = "raw";
  int count = 300, width = 640, height = 480, jpeg_quality = 90, zlib_level = 1;
  double rate = 30.0;
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL, else the project default)");
  app.add_option("--mode", mode, "frames: a test pattern; all-types: one good message of each type; "
                                 "malformed: truncated, wrong-size and unknown-enum messages of each type; "
                                 "flood: --count invalid messages on each channel at --rate (random bytes, random bytes "
                                 "behind the right fingerprint, valid messages with one inconsistent field)")
      ->check(CLI::IsMember({"frames", "all-types", "malformed", "flood"}))
      ->capture_default_str();
  app.add_option("--channel", channel, "Frame channel")->capture_default_str();
  unsigned seed = 1;
  std::string flood_channels = "all";
  app.add_option("--seed", seed, "flood: random seed")->capture_default_str();
  app.add_option("--flood-channels", flood_channels, "flood: all, or one of frame, cloud, segments, detections, status")
      ->check(CLI::IsMember({"all", "frame", "cloud", "segments", "detections", "status"}))
      ->capture_default_str();
  app.add_option("--count", count, "Frames to publish (flood: messages per channel)")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--rate", rate, "Frames per second")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--width", width)->check(CLI::Range(1, kMaxImageSide))->capture_default_str();
  app.add_option("--height", height)->check(CLI::Range(1, kMaxImageSide))->capture_default_str();
  app.add_option("--color", color, "raw or jpeg")->check(CLI::IsMember({"raw", "jpeg"}))->capture_default_str();
  app.add_option("--jpeg-quality", jpeg_quality)->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--depth", depth, "raw, zlib or zstd")->check(CLI::IsMember({"raw", "zlib", "zstd"}))->capture_default_str();
  app.add_option("--zlib-level", zlib_level)->check(CLI::Range(0, 9))->capture_default_str();
  std::string color_image, depth_image;
  double depth_scale = 5000.0;
  app.add_option("--color-image", color_image, "Publish this colour image instead of the test pattern")
      ->check(CLI::ExistingFile);
  app.add_option("--depth-image", depth_image, "and this 16-bit depth image (same size)")->check(CLI::ExistingFile);
  app.add_option("--depth-scale", depth_scale, "Depth image units per metre (TUM: 5000)")->capture_default_str();
  if (int rc = parseCommandLine(app, argc, argv); rc >= 0) return rc;

  lcm::LCM lcm(resolveLcmUrl(url));
  if (!lcm.good()) {
    std::cerr << "rgbd-test-publisher: cannot open LCM URL '" << resolveLcmUrl(url) << "'\n";
    return 1;
  }
  if (mode == "all-types") {
    const frame_t f = test::makeFrame(64, 48, true);
    const point_cloud_t c = test::makeCloud();
    const segment_list_t s = test::makeSegments();
    const detection_list_t d = test::makeDetections();
    const status_t st = test::makeStatus();
    lcm.publish(kFrameChannel, &f);
    lcm.publish(kCloudChannel, &c);
    lcm.publish(kSegmentsChannel, &s);
    lcm.publish(kDetectionsChannel, &d);
    lcm.publish(kStatusChannel, &st);
    std::cout << "sent 5\n";
    return 0;
  }
  if (mode == "flood") {
    std::mt19937 rng(seed);
    const frame_t frame = test::makeFrame(64, 48, false);
    const point_cloud_t cloud = test::makeCloud();
    const segment_list_t segments = test::makeSegments();
    const detection_list_t detections = test::makeDetections();
    const status_t status = test::makeStatus();
    const auto fm = frameMutators();
    const auto cm = cloudMutators();
    const auto sm = segmentMutators();
    const auto dm = detectionMutators();
    const auto stm = statusMutators();
    const auto period = std::chrono::duration<double>(1.0 / rate);
    auto next = std::chrono::steady_clock::now();
    std::map<std::string, int> sent;
    auto send = [&](const std::string& name, const std::string& chan, const std::vector<uint8_t>& buf) {
      if (flood_channels != "all" && flood_channels != name) return;
      lcm.publish(chan, buf.data(), static_cast<unsigned>(buf.size()));
      ++sent[chan];
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    };
    for (int i = 0; i < count; ++i) {
      send("frame", kFrameChannel, floodMessage(frame, fm, i, rng));
      send("cloud", kCloudChannel, floodMessage(cloud, cm, i, rng));
      send("segments", kSegmentsChannel, floodMessage(segments, sm, i, rng));
      send("detections", kDetectionsChannel, floodMessage(detections, dm, i, rng));
      send("status", kStatusChannel, floodMessage(status, stm, i, rng));
    }
    for (const auto& [chan, n] : sent) std::cout << "flood " << chan << "=" << n << "\n";
    return 0;
  }
  if (mode == "malformed") {
    int sent = 0;
    publishMalformed<frame_t>(lcm, kFrameChannel, test::makeFrame(64, 48, false),
                              [](frame_t& m) { m.width = 65; }, [](frame_t& m) { m.depth_encoding = 7; }, sent);
    publishMalformed<point_cloud_t>(lcm, kCloudChannel, test::makeCloud(),
                                    [](point_cloud_t& m) { m.width += 1; }, [](point_cloud_t& m) { m.filter_mode = 9; },
                                    sent);
    publishMalformed<segment_list_t>(lcm, kSegmentsChannel, test::makeSegments(),
                                     [](segment_list_t& m) { m.label_width = 3; },
                                     [](segment_list_t& m) { m.label_encoding = 5; }, sent);
    publishMalformed<detection_list_t>(lcm, kDetectionsChannel, test::makeDetections(),
                                       [](detection_list_t& m) { m.best = m.num_detections; },
                                       [](detection_list_t& m) { m.detections[0].method = 42; }, sent);
    publishMalformed<status_t>(lcm, kStatusChannel, test::makeStatus(), [](status_t& m) { m.received = -3; },
                               [](status_t& m) { m.state = 11; }, sent);
    std::cout << "sent " << sent << "\n";
    return 0;
  }

  FrameEncoding enc;
  enc.color = color == "jpeg" ? ColorEncoding::kJpeg : ColorEncoding::kRaw;
  enc.depth = depth == "zlib" ? DepthEncoding::kZlib : depth == "zstd" ? DepthEncoding::kZstd : DepthEncoding::kRaw;
  enc.jpeg_quality = jpeg_quality;
  enc.zlib_level = zlib_level;
  RgbdFrame base = test::makeRgbdFrame(width, height);
  if (!color_image.empty() || !depth_image.empty()) {
    cv::Mat bgr = cv::imread(color_image, cv::IMREAD_COLOR);
    cv::Mat depth16 = cv::imread(depth_image, cv::IMREAD_UNCHANGED);
    if (bgr.empty() || depth16.type() != CV_16UC1 || depth16.size() != bgr.size()) {
      std::cerr << "rgbd-test-publisher: need a readable --color-image and a 16-bit --depth-image of its size\n";
      return 1;
    }
    cv::cvtColor(bgr, base.color, cv::COLOR_BGR2RGB);
    base.depth = depthToMillimetres(depth16, depth_scale);
    base.camera.width = bgr.cols;
    base.camera.height = bgr.rows;
  }
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = std::chrono::steady_clock::now();
  size_t bytes = 0;
  for (int i = 0; i < count; ++i) {
    base.seq = i;
    base.utime = nowMicros();
    const frame_t msg = encodeFrame(base, enc);
    bytes += msg.getEncodedSize();
    lcm.publish(channel, &msg);
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  std::cout << "sent " << count << " frames, " << bytes / count << " bytes each\n";
  return 0;
}

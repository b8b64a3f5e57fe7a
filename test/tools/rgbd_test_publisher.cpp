// rgbd-test-publisher: publishes the project's messages for tests and demos:
// N frames of a test pattern at a rate, one good message of every type, or
// malformed variants of every type (truncated, wrong sizes, unknown enums).
#include <chrono>
#include <iostream>
#include <thread>

#include "rgbd/config.hpp"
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rgbd-test-publisher: publishes test frames and good or malformed messages of every rgbd type"};
  std::string url, channel = kFrameChannel, mode = "frames", color = "raw", depth = "raw";
  int count = 300, width = 640, height = 480, jpeg_quality = 90, zlib_level = 1;
  double rate = 30.0;
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL, else the project default)");
  app.add_option("--mode", mode, "frames: a test pattern; all-types: one good message of each type; "
                                 "malformed: truncated, wrong-size and unknown-enum messages of each type")
      ->check(CLI::IsMember({"frames", "all-types", "malformed"}))
      ->capture_default_str();
  app.add_option("--channel", channel, "Frame channel")->capture_default_str();
  app.add_option("--count", count, "Frames to publish")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--rate", rate, "Frames per second")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--width", width)->check(CLI::Range(1, kMaxImageSide))->capture_default_str();
  app.add_option("--height", height)->check(CLI::Range(1, kMaxImageSide))->capture_default_str();
  app.add_option("--color", color, "raw or jpeg")->check(CLI::IsMember({"raw", "jpeg"}))->capture_default_str();
  app.add_option("--jpeg-quality", jpeg_quality)->check(CLI::Range(1, 100))->capture_default_str();
  app.add_option("--depth", depth, "raw or zlib")->check(CLI::IsMember({"raw", "zlib"}))->capture_default_str();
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
  enc.depth = depth == "zlib" ? DepthEncoding::kZlib : DepthEncoding::kRaw;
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

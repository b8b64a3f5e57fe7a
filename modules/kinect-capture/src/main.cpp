// kinect-capture: publishes one rgbd::frame_t per sensor frame (or per frame
// of a recording / dataset) on RGBD_FRAME, with its intrinsics, a sequence
// number and its capture time. A live sensor that is lost is retried with
// the node's status DEGRADED; a file source that fails ends the program.
#include <malloc.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "rgbd/capture/options.hpp"
#include "rgbd/capture/sources.hpp"
#include "rgbd/compression.hpp"
#include "rgbd/config.hpp"
#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/status_t.hpp"

using namespace rgbd;
using namespace rgbd::capture;

namespace {

bool looksLive(const std::string& uri) {
  return (uri.rfind("openni2:", 0) == 0 && uri.find(".oni") == std::string::npos) || uri.rfind("freenect:", 0) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Frame-sized buffers (0.1-1.5 MB) come and go every frame; without this glibc
  // maps and unmaps each one and pays the page faults of fresh pages every time.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  CLI::App app{"kinect-capture: publishes RGB-D frames (rgbd::frame_t) from a sensor, a recording or a dataset"};
  NodeOptions node_options;
  node_options.module = "kinect-capture";
  addNodeOptions(app, node_options);
  SourceOptions source_options;
  addSourceOptions(app, source_options, "openni2:");
  FrameEncoding encoding;
  addEncodingOptions(app, encoding);
  std::string channel = kFrameChannel;
  double max_rate = 0.0, speed = 1.0, retry_period = 1.0, duration = 0.0;
  int decimate = 1, preload = 0;
  int64_t max_frames = 0;
  bool wait_for_device = false;
  std::string stamp = "now";
  app.add_option("--channel", channel, "Channel the frames are published on")->capture_default_str();
  app.add_option("--max-rate", max_rate, "Publish at most this many frames a second (0 = every frame)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--decimate", decimate, "Publish every N-th frame of the source")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--speed", speed, "File sources: playback speed relative to the recorded rate (0 = as fast as possible)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stamp", stamp, "File sources: capture time published: now (time of publication) or recorded")
      ->capture_default_str()
      ->check(CLI::IsMember({"now", "recorded"}));
  app.add_option("--max-frames", max_frames, "Stop after publishing this many frames (0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", duration, "Stop after this many seconds (0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--preload", preload,
                 "File sources: read the first N frames into memory once and replay them from there (no file "
                 "reading or image decoding per frame, as from a live sensor; ~1.5 MB a 640x480 frame; 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(0, 2000));
  std::string pace_by;
  int in_flight = 2;
  double pace_timeout = 10.0;
  app.add_option("--pace-by", pace_by,
                 "File sources: a channel of rgbd::detection_list_t; publish a frame only when the detections of the "
                 "frame --in-flight frames before it have arrived (a closed loop: 'flat out' at the pace the pipeline "
                 "takes, without flooding it; \"\" or none = off)");
  app.add_option("--in-flight", in_flight, "With --pace-by: frames published but not yet detected")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--pace-timeout", pace_timeout,
                 "With --pace-by: seconds without detections after which the next frame goes out anyway")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  app.add_flag("--wait-for-device", wait_for_device, "Live sources: retry until the device appears instead of exiting");
  app.add_option("--retry-period", retry_period, "Live sources: seconds between attempts to reopen a lost device")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 600.0));
  enableYamlConfig(app, "kinect-capture");
  if (const int code = parseCommandLine(app, argc, argv); code >= 0) return code;

  try {
    finishSourceOptions(app, source_options);
  } catch (const SourceError& e) {
    std::fprintf(stderr, "kinect-capture: %s\n", e.what());
    return 2;
  }

  std::unique_ptr<LcmNode> node;
  try {
    node = std::make_unique<LcmNode>(node_options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinect-capture: %s\n", e.what());
    return 1;
  }

  // --pace-by: the newest frame seq whose detections arrived.
  int64_t detected_seq = -1;
  if (pace_by == "none") pace_by.clear();
  if (!pace_by.empty())
    node->subscribe<detection_list_t>(
        pace_by, [&](const detection_list_t& d) { detected_seq = std::max(detected_seq, d.seq); }, 2,
        /*track_sequence=*/false);

  const bool live_uri = looksLive(source_options.uri);
  std::unique_ptr<FrameSource> source;
  try {
    if (preload > 0 && !live_uri) {
      SourceOptions once = source_options;
      once.loop = false;
      source = std::make_unique<PreloadedSource>(openSource(once), static_cast<size_t>(preload), source_options.loop);
    } else {
      source = openSource(source_options);
    }
  } catch (const SourceError& e) {
    if (!(live_uri && wait_for_device)) {
      std::fprintf(stderr, "kinect-capture: %s\n", e.what());
      return 1;
    }
    spdlog::warn("kinect-capture: {}; retrying every {} s", e.what(), retry_period);
    node->setState(status_t::STATE_DEGRADED);
    node->reportError(e.what());
  }

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_publish = Clock::time_point::min(), next_due = Clock::time_point::min();
  auto next_retry = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(retry_period));
  const bool file_source = source ? !source->live() : !live_uri;
  int64_t read = 0, published = 0, rate_limited = 0, last_skipped = 0, reconnects = 0;
  int64_t first_utime = -1;
  Clock::time_point first_wall;
  int exit_code = 0;

  auto secondsSince = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  // Sleeps until `t` while keeping the heartbeat going.
  auto waitUntil = [&](Clock::time_point t) {
    while (node->ok() && Clock::now() < t) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
      node->spinOnce(static_cast<int>(std::clamp<int64_t>(left, 0, 50)));
    }
  };

  while (node->ok()) {
    if (duration > 0 && secondsSince(start) >= duration) break;
    if (!source) {
      waitUntil(next_retry);
      if (!node->ok()) break;
      next_retry = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(retry_period));
      try {
        source = openSource(source_options);
        last_skipped = 0;
        ++reconnects;
        spdlog::info("kinect-capture: {} is back", source->name());
        node->setState(status_t::STATE_OK);
      } catch (const SourceError& e) {
        node->reportError(e.what());
      }
      continue;
    }
    RgbdFrame frame;
    bool got = false;
    try {
      got = source->next(frame);
    } catch (const SourceError& e) {
      if (!source->live()) {
        std::fprintf(stderr, "kinect-capture: %s\n", e.what());
        exit_code = 1;
        break;
      }
      spdlog::warn("kinect-capture: {}; retrying every {} s", e.what(), retry_period);
      node->setState(status_t::STATE_DEGRADED);
      node->reportError(e.what());
      node->publishStatus();
      source.reset();
      next_retry = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(retry_period));
      continue;
    }
    if (!got) break;  // a file source has ended (and --loop is off)
    if (source->skipped() > last_skipped) {
      node->countDropped(source->skipped() - last_skipped);
      last_skipped = source->skipped();
    }
    if ((read++ % decimate) != 0) continue;

    if (file_source && speed > 0) {
      // Recorded pace: capture-time differences, scaled by --speed.
      if (first_utime < 0) {
        first_utime = frame.utime;
        first_wall = Clock::now();
      }
      waitUntil(first_wall + std::chrono::microseconds(static_cast<int64_t>((frame.utime - first_utime) / speed)));
    }
    if (max_rate > 0 && file_source) {
      // A fixed schedule, one period after the previous slot (not after the previous
      // publish, which would add the encoding time to every period: 27 Hz for 30).
      // After falling more than a period behind it starts over instead of bursting.
      const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / max_rate));
      if (next_due == Clock::time_point::min() || Clock::now() > next_due + period) next_due = Clock::now();
      waitUntil(next_due);
      next_due += period;
    } else if (max_rate > 0 && last_publish != Clock::time_point::min()) {
      const auto earliest = last_publish + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / max_rate));
      if (Clock::now() < earliest) {  // a live sensor does not wait: this frame is left out
        ++rate_limited;
        continue;
      }
    }
    if (!pace_by.empty() && file_source) {
      // Wait until frame (published - in_flight) is detected, or nothing came for --pace-timeout
      // (a frame lost on the way must not stop the loop).
      auto last_progress = Clock::now();
      int64_t seen = detected_seq;
      while (node->ok() && detected_seq < published - in_flight &&
             secondsSince(last_progress) < pace_timeout) {
        node->spinOnce(5);
        if (detected_seq != seen) {
          seen = detected_seq;
          last_progress = Clock::now();
        }
      }
    }
    if (!node->ok()) break;
    if (file_source && stamp == "now") frame.utime = nowMicros();
    frame.seq = published;
    frame_t msg;
    try {
      msg = encodeFrame(frame, encoding);
    } catch (const CodecError& e) {
      std::fprintf(stderr, "kinect-capture: %s: %s\n", source->name().c_str(), e.what());
      exit_code = 1;
      break;
    }
    node->publish(channel, msg);
    node->setState(status_t::STATE_OK);
    last_publish = Clock::now();
    ++published;
    node->spinOnce(0);
    if (max_frames > 0 && published >= max_frames) break;
  }
  const double seconds = secondsSince(start);
  node->setState(status_t::STATE_STOPPING);
  node->publishStatus();
  source.reset();  // closes the device before the summary (and before LCM goes away)
  std::printf("kinect-capture: published %lld frames in %.2f s (%.2f Hz) from %s; source skipped %lld, rate-limited %lld, reconnects %lld\n",
              static_cast<long long>(published), seconds, seconds > 0 ? published / seconds : 0.0,
              source_options.uri.c_str(), static_cast<long long>(last_skipped), static_cast<long long>(rate_limited),
              static_cast<long long>(reconnects));
  return exit_code;
}

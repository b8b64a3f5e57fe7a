#include "rgbd/capture/capture_loop.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>

#include "rgbd/capture/sources.hpp"
#include "rgbd/compression.hpp"
#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/status_t.hpp"

namespace rgbd::capture {
namespace {
double secondsSince(PaceClock::time_point t) {
  return std::chrono::duration<double>(PaceClock::now() - t).count();
}
}  // namespace

void addCaptureOptions(CLI::App& app, CaptureOptions& o) {
  app.add_option("--channel", o.channel, "Channel the frames are published on")->capture_default_str();
  app.add_option("--max-rate", o.max_rate, "Publish at most this many frames a second (0 = every frame)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--decimate", o.decimate, "Publish every N-th frame of the source")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--speed", o.speed, "File sources: playback speed relative to the recorded rate (0 = as fast as possible)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stamp", o.stamp, "File sources: capture time published: now (time of publication) or recorded")
      ->capture_default_str()
      ->check(CLI::IsMember({"now", "recorded"}));
  app.add_option("--max-frames", o.max_frames, "Stop after publishing this many frames (0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration", o.duration, "Stop after this many seconds (0 = no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--preload", o.preload,
                 "File sources: read the first N frames into memory once and replay them from there (no file "
                 "reading or image decoding per frame, as from a live sensor; ~1.5 MB a 640x480 frame; 0 = off)")
      ->capture_default_str()
      ->check(CLI::Range(0, 2000));
  app.add_option("--pace-by", o.pace_by,
                 "File sources: a channel of rgbd::detection_list_t; publish a frame only when the detections of the "
                 "frame --in-flight frames before it have arrived (a closed loop: 'flat out' at the pace the pipeline "
                 "takes, without flooding it; \"\" or none = off)");
  app.add_option("--in-flight", o.in_flight, "With --pace-by: frames published but not yet detected")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  app.add_option("--pace-timeout", o.pace_timeout,
                 "With --pace-by: seconds without detections after which the next frame goes out anyway")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 600.0));
  app.add_flag("--wait-for-device", o.wait_for_device, "Live sources: retry until the device appears instead of exiting");
  app.add_option("--retry-period", o.retry_period, "Live sources: seconds between attempts to reopen a lost device")
      ->capture_default_str()
      ->check(CLI::Range(0.05, 600.0));
}

CaptureLoop::CaptureLoop(LcmNode& node, SourceOptions source_options, CaptureOptions options)
    : node_(node),
      source_options_(std::move(source_options)),
      options_(std::move(options)),
      gate_(options_.in_flight, options_.pace_timeout),
      retry_period_(std::chrono::duration_cast<PaceClock::duration>(std::chrono::duration<double>(options_.retry_period))) {
  if (options_.pace_by == "none") options_.pace_by.clear();
  if (!options_.pace_by.empty())
    node_.subscribe<detection_list_t>(
        options_.pace_by, [this](const detection_list_t& d) { gate_.detected(d.seq); }, 2, /*track_sequence=*/false);
  try {
    source_ = open();
    file_source_ = !source_->live();
  } catch (const SourceError& e) {
    if (!(e.live() && options_.wait_for_device)) throw;
    spdlog::warn("kinect-capture: {}; retrying every {} s", e.what(), options_.retry_period);
    node_.setState(status_t::STATE_DEGRADED);
    node_.reportError(e.what());
    file_source_ = false;
  }
  pacer_ = Pacer(PacerOptions{file_source_, options_.decimate, options_.speed, options_.max_rate});
}

CaptureLoop::~CaptureLoop() = default;

std::unique_ptr<FrameSource> CaptureLoop::open() const {
  if (options_.preload <= 0) return openSource(source_options_);
  SourceOptions once = source_options_;
  once.loop = false;
  std::unique_ptr<FrameSource> source = openSource(once);
  if (source->live()) return source;  // a live sensor is not preloaded
  return std::make_unique<PreloadedSource>(std::move(source), static_cast<size_t>(options_.preload),
                                           source_options_.loop);
}

int CaptureLoop::run() {
  const auto start = PaceClock::now();
  next_retry_ = start + retry_period_;
  int exit_code = 0;
  while (node_.ok()) {
    if (options_.duration > 0 && secondsSince(start) >= options_.duration) break;
    if (!source_) {
      reopen();
      continue;
    }
    RgbdFrame frame;
    const Read got = read(frame);
    if (got == Read::kLost) continue;
    if (got != Read::kFrame) {
      exit_code = got == Read::kFailed ? 1 : 0;
      break;  // kEnd: a file source has ended (and --loop is off)
    }
    if (!pacer_.keep() || !pace(frame)) continue;
    if (!node_.ok()) break;
    if (!publish(frame)) {
      exit_code = 1;
      break;
    }
    if (options_.max_frames > 0 && published_ >= options_.max_frames) break;
  }
  seconds_ = secondsSince(start);
  node_.setState(status_t::STATE_STOPPING);
  node_.publishStatus();
  source_.reset();  // closes the device before the summary (and before LCM goes away)
  return exit_code;
}

void CaptureLoop::reopen() {
  waitUntil(next_retry_);
  if (!node_.ok()) return;
  next_retry_ = PaceClock::now() + retry_period_;
  try {
    source_ = openSource(source_options_);
    last_skipped_ = 0;
    ++reconnects_;
    spdlog::info("kinect-capture: {} is back", source_->name());
    node_.setState(status_t::STATE_OK);
  } catch (const SourceError& e) {
    node_.reportError(e.what());
  }
}

CaptureLoop::Read CaptureLoop::read(RgbdFrame& frame) {
  try {
    if (!source_->next(frame)) return Read::kEnd;
  } catch (const SourceError& e) {
    if (!source_->live()) {
      std::fprintf(stderr, "kinect-capture: %s\n", e.what());
      return Read::kFailed;
    }
    spdlog::warn("kinect-capture: {}; retrying every {} s", e.what(), options_.retry_period);
    node_.setState(status_t::STATE_DEGRADED);
    node_.reportError(e.what());
    node_.publishStatus();
    source_.reset();
    next_retry_ = PaceClock::now() + retry_period_;
    return Read::kLost;
  }
  if (source_->skipped() > last_skipped_) {
    node_.countDropped(source_->skipped() - last_skipped_);
    last_skipped_ = source_->skipped();
  }
  return Read::kFrame;
}

bool CaptureLoop::pace(const RgbdFrame& frame) {
  waitUntil(pacer_.recordedDue(frame.utime, PaceClock::now()));
  const auto slot = pacer_.rateSlot(PaceClock::now());
  if (!slot) return false;
  waitUntil(*slot);
  if (!options_.pace_by.empty() && file_source_) {
    gate_.startWaiting(PaceClock::now());
    while (node_.ok() && !gate_.open(published_, PaceClock::now())) node_.spinOnce(5);
  }
  return true;
}

bool CaptureLoop::publish(RgbdFrame& frame) {
  if (file_source_ && options_.stamp == "now") frame.utime = nowMicros();
  frame.seq = published_;
  frame_t msg;
  try {
    msg = encodeFrame(frame, options_.encoding);
  } catch (const CodecError& e) {
    std::fprintf(stderr, "kinect-capture: %s: %s\n", source_->name().c_str(), e.what());
    return false;
  }
  node_.publish(options_.channel, msg);
  node_.setState(status_t::STATE_OK);
  pacer_.published(PaceClock::now());
  ++published_;
  node_.spinOnce(0);
  return true;
}

// Sleeps until `t` while keeping the heartbeat going.
void CaptureLoop::waitUntil(PaceClock::time_point t) {
  while (node_.ok() && PaceClock::now() < t) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(t - PaceClock::now()).count();
    node_.spinOnce(static_cast<int>(std::clamp<int64_t>(left, 0, 50)));
  }
}

std::string CaptureLoop::summary() const {
  const char* format = "published %lld frames in %.2f s (%.2f Hz) from %s; source skipped %lld, rate-limited %lld, "
                       "reconnects %lld";
  auto print = [&](char* out, size_t size) {
    return std::snprintf(out, size, format, static_cast<long long>(published_), seconds_,
                         seconds_ > 0 ? published_ / seconds_ : 0.0, source_options_.uri.c_str(),
                         static_cast<long long>(last_skipped_), static_cast<long long>(pacer_.rateLimited()),
                         static_cast<long long>(reconnects_));
  };
  std::string line(static_cast<size_t>(print(nullptr, 0)) + 1, '\0');
  line.resize(static_cast<size_t>(print(line.data(), line.size())));
  return line;
}

}  // namespace rgbd::capture

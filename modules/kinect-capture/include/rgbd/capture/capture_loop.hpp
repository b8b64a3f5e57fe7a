#pragma once
// The loop of the kinect-capture node: reads a FrameSource, decimates, paces
// (Pacer, InFlightGate), renumbers and publishes rgbd::frame_t on an LcmNode.
// A live sensor that is absent or lost is retried every --retry-period with the
// node's status DEGRADED; a file source that fails ends the loop with exit code 1.
// Kept out of main.cpp so tests drive it in-process over memq://.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>

#include "rgbd/capture/frame_source.hpp"
#include "rgbd/capture/pacer.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/lcm_node.hpp"

namespace rgbd::capture {

struct CaptureOptions {
  std::string channel = kFrameChannel;  ///< where the frames are published
  FrameEncoding encoding;               ///< see addEncodingOptions
  double max_rate = 0.0;       ///< frames a second at most (0 = every frame)
  int decimate = 1;            ///< publish every Nth frame of the source, 1..1000
  double speed = 1.0;          ///< file sources: playback speed relative to the recorded rate (0 = flat out)
  std::string stamp = "now";   ///< file sources: capture time published, "now" or "recorded"
  int64_t max_frames = 0;      ///< stop after publishing this many (0 = no limit)
  double duration = 0.0;       ///< stop after this many seconds (0 = no limit)
  int preload = 0;             ///< file sources: replay the first N frames from memory (0 = off)
  std::string pace_by;         ///< file sources: channel of detections closing the loop ("" or "none" = off)
  int in_flight = 2;           ///< with pace_by: frames published but not yet detected, 1..100
  double pace_timeout = 10.0;  ///< with pace_by: seconds without detections before the next frame goes anyway
  bool wait_for_device = false;  ///< live sources: retry until the device appears instead of failing
  double retry_period = 1.0;   ///< live sources: seconds between attempts to reopen a lost device
};

/// --channel, --max-rate, --decimate, --speed, --stamp, --max-frames, --duration, --preload,
/// --pace-by, --in-flight, --pace-timeout, --wait-for-device, --retry-period (not the encoding's).
void addCaptureOptions(CLI::App& app, CaptureOptions& options);

class CaptureLoop {
 public:
  /// Opens the source (with --preload, a file source is read into memory) and
  /// subscribes --pace-by on `node`. Throws SourceError with the reason, except
  /// for a live device with wait_for_device: that one is retried by run().
  CaptureLoop(LcmNode& node, SourceOptions source_options, CaptureOptions options);
  ~CaptureLoop();

  /// Publishes until the source ends, max_frames, duration or a stop; then sends
  /// the STOPPING status and closes the source. Returns the exit code: 1 when a
  /// file source fails or a frame cannot be encoded (said on stderr), else 0.
  int run();

  int64_t published() const { return published_; }
  int64_t rateLimited() const { return pacer_.rateLimited(); }
  int64_t reconnects() const { return reconnects_; }
  int64_t skipped() const { return last_skipped_; }
  /// "published N frames in S s (H Hz) from URI; source skipped K, rate-limited R, reconnects C".
  std::string summary() const;

 private:
  enum class Read { kFrame, kEnd, kLost, kFailed };
  std::unique_ptr<FrameSource> open() const;
  void reopen();
  Read read(RgbdFrame& frame);
  bool pace(const RgbdFrame& frame);
  bool publish(RgbdFrame& frame);
  void waitUntil(PaceClock::time_point t);

  LcmNode& node_;
  SourceOptions source_options_;
  CaptureOptions options_;
  std::unique_ptr<FrameSource> source_;
  bool file_source_ = true;
  Pacer pacer_;
  InFlightGate gate_;
  PaceClock::duration retry_period_{};
  PaceClock::time_point next_retry_{};
  int64_t published_ = 0, last_skipped_ = 0, reconnects_ = 0;
  double seconds_ = 0.0;
};

}  // namespace rgbd::capture

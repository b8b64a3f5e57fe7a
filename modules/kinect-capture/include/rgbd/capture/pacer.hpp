#pragma once
// When kinect-capture lets a frame out: decimation, a file source's recorded
// pace (scaled by --speed), a maximum rate (a fixed schedule for file sources;
// for a live sensor, frames that come too soon are left out), and the closed
// loop of --pace-by (frames in flight). Plain time arithmetic on the time given
// by the caller, as MIT kinect-lcm's rate_t, so tests need no sleeping.
#include <chrono>
#include <cstdint>
#include <optional>

namespace rgbd::capture {

using PaceClock = std::chrono::steady_clock;

struct PacerOptions {
  bool file_source = true;  ///< a recording or dataset (false: a live sensor)
  int decimate = 1;         ///< let every Nth frame read through (>= 1)
  double speed = 1.0;       ///< file sources: recorded spacing divided by this; 0 = as fast as possible
  double max_rate = 0.0;    ///< frames a second at most; 0 = no limit
};

class Pacer {
 public:
  Pacer() = default;
  explicit Pacer(PacerOptions options);

  /// Counts a frame read from the source; true for the ones decimation keeps (1st, N+1th, ...).
  bool keep();
  /// File sources at speed > 0: when the frame captured at `utime` (us) is due,
  /// the first one at `now` and each later one its capture-time difference / speed
  /// after it. Otherwise `now`.
  PaceClock::time_point recordedDue(int64_t utime, PaceClock::time_point now);
  /// With a max rate. File sources: the next slot of a fixed schedule, one period
  /// after the previous slot (not after the previous publish, which would add the
  /// encoding time to every period: 27 Hz for 30); more than a period behind, it
  /// starts over at `now` instead of bursting. Live sources: nullopt when the frame
  /// comes less than a period after the last one published (it is left out and
  /// counted), else `now`. Without a max rate: `now`.
  std::optional<PaceClock::time_point> rateSlot(PaceClock::time_point now);
  /// The frame went out at `now`.
  void published(PaceClock::time_point now) { last_publish_ = now; }
  /// Live frames left out by the max rate.
  int64_t rateLimited() const { return rate_limited_; }

 private:
  PacerOptions options_;
  PaceClock::duration period_{};
  int64_t read_ = 0, rate_limited_ = 0, first_utime_ = -1;
  PaceClock::time_point first_wall_{}, next_due_ = PaceClock::time_point::min(),
      last_publish_ = PaceClock::time_point::min();
};

/// --pace-by: frame number `published` goes out once the detections of frame
/// `published - in_flight` have arrived, or after `timeout_s` without any new
/// detections (a frame lost on the way must not stop the loop).
class InFlightGate {
 public:
  InFlightGate(int in_flight = 2, double timeout_s = 10.0);
  /// Detections of frame `seq` arrived.
  void detected(int64_t seq);
  /// The caller starts waiting at `now` (the timeout counts from here or the last progress).
  void startWaiting(PaceClock::time_point now);
  /// True when frame number `published` (frames published so far) may go out at `now`.
  bool open(int64_t published, PaceClock::time_point now);
  /// The newest frame whose detections arrived (-1: none yet).
  int64_t detectedSeq() const { return detected_; }

 private:
  int in_flight_;
  PaceClock::duration timeout_;
  int64_t detected_ = -1, seen_ = -1;
  PaceClock::time_point last_progress_{};
};

}  // namespace rgbd::capture

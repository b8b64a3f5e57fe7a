#include "rgbd/capture/pacer.hpp"

#include <algorithm>

namespace rgbd::capture {
namespace {
PaceClock::duration seconds(double s) {
  return std::chrono::duration_cast<PaceClock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

Pacer::Pacer(PacerOptions options) : options_(options) {
  options_.decimate = std::max(1, options_.decimate);
  if (options_.max_rate > 0) period_ = seconds(1.0 / options_.max_rate);
}

bool Pacer::keep() { return (read_++ % options_.decimate) == 0; }

PaceClock::time_point Pacer::recordedDue(int64_t utime, PaceClock::time_point now) {
  if (!options_.file_source || options_.speed <= 0) return now;
  if (first_utime_ < 0) {
    first_utime_ = utime;
    first_wall_ = now;
  }
  return first_wall_ + std::chrono::microseconds(static_cast<int64_t>((utime - first_utime_) / options_.speed));
}

std::optional<PaceClock::time_point> Pacer::rateSlot(PaceClock::time_point now) {
  if (options_.max_rate <= 0) return now;
  if (options_.file_source) {
    if (next_due_ == PaceClock::time_point::min() || now > next_due_ + period_) next_due_ = now;
    const PaceClock::time_point slot = next_due_;
    next_due_ += period_;
    return slot;
  }
  if (last_publish_ != PaceClock::time_point::min() && now < last_publish_ + period_) {
    ++rate_limited_;  // a live sensor does not wait: this frame is left out
    return std::nullopt;
  }
  return now;
}

InFlightGate::InFlightGate(int in_flight, double timeout_s) : in_flight_(in_flight), timeout_(seconds(timeout_s)) {}

void InFlightGate::detected(int64_t seq) { detected_ = std::max(detected_, seq); }

void InFlightGate::startWaiting(PaceClock::time_point now) {
  seen_ = detected_;
  last_progress_ = now;
}

bool InFlightGate::open(int64_t published, PaceClock::time_point now) {
  if (detected_ != seen_) {
    seen_ = detected_;
    last_progress_ = now;
  }
  return detected_ >= published - in_flight_ || now - last_progress_ >= timeout_;
}

}  // namespace rgbd::capture

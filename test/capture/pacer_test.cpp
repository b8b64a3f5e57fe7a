// kinect-capture's pacing on given times (no sleeping): decimation, a file
// source's recorded pace, the max rate (a fixed schedule for files, frames left
// out for a live sensor) and the --pace-by gate.
#include <gtest/gtest.h>

#include "rgbd/capture/pacer.hpp"

using namespace rgbd::capture;
using std::chrono::milliseconds;

namespace {
const PaceClock::time_point t0 = PaceClock::time_point{} + std::chrono::hours(1);

PacerOptions options(bool file_source, int decimate, double speed, double max_rate) {
  PacerOptions o;
  o.file_source = file_source;
  o.decimate = decimate;
  o.speed = speed;
  o.max_rate = max_rate;
  return o;
}
}  // namespace

TEST(Pacer, DecimationKeepsTheFirstOfEveryN) {
  Pacer p(options(true, 3, 0, 0));
  std::vector<bool> kept;
  for (int i = 0; i < 7; ++i) kept.push_back(p.keep());
  EXPECT_EQ(kept, (std::vector<bool>{true, false, false, true, false, false, true}));
  Pacer every(options(true, 1, 0, 0));
  EXPECT_TRUE(every.keep() && every.keep());
}

TEST(Pacer, RecordedPaceScaledBySpeed) {
  Pacer p(options(true, 1, 2.0, 0));
  EXPECT_EQ(p.recordedDue(5000000, t0), t0);  // the first frame: now
  // 1 s of capture time later at speed 2: half a second after the first, whenever asked.
  EXPECT_EQ(p.recordedDue(6000000, t0 + milliseconds(10)), t0 + milliseconds(500));
  EXPECT_EQ(p.recordedDue(7000000, t0 + milliseconds(900)), t0 + milliseconds(1000));
  Pacer flat_out(options(true, 1, 0.0, 0));
  flat_out.recordedDue(5000000, t0);
  EXPECT_EQ(flat_out.recordedDue(9000000, t0 + milliseconds(1)), t0 + milliseconds(1));
  Pacer live(options(false, 1, 1.0, 0));
  live.recordedDue(5000000, t0);
  EXPECT_EQ(live.recordedDue(9000000, t0 + milliseconds(1)), t0 + milliseconds(1));
}

TEST(Pacer, FileSourceMaxRateIsAFixedScheduleThatStartsOverWhenBehind) {
  Pacer p(options(true, 1, 0, 10.0));  // 100 ms slots
  EXPECT_EQ(p.rateSlot(t0), t0);
  // Asked 30 ms later (the encoding took 30 ms): the slot is one period after the last slot.
  EXPECT_EQ(p.rateSlot(t0 + milliseconds(30)), t0 + milliseconds(100));
  EXPECT_EQ(p.rateSlot(t0 + milliseconds(150)), t0 + milliseconds(200));
  // More than a period behind the next slot (300 ms): start over instead of bursting.
  EXPECT_EQ(p.rateSlot(t0 + milliseconds(450)), t0 + milliseconds(450));
  EXPECT_EQ(p.rateSlot(t0 + milliseconds(460)), t0 + milliseconds(550));
  EXPECT_EQ(p.rateLimited(), 0);
}

TEST(Pacer, LiveSourceMaxRateLeavesFramesOut) {
  Pacer p(options(false, 1, 1.0, 10.0));
  ASSERT_TRUE(p.rateSlot(t0));  // nothing published yet
  EXPECT_EQ(*p.rateSlot(t0), t0);
  p.published(t0);
  EXPECT_FALSE(p.rateSlot(t0 + milliseconds(33)));
  EXPECT_FALSE(p.rateSlot(t0 + milliseconds(66)));
  EXPECT_EQ(p.rateLimited(), 2);
  ASSERT_TRUE(p.rateSlot(t0 + milliseconds(100)));
  EXPECT_EQ(*p.rateSlot(t0 + milliseconds(100)), t0 + milliseconds(100));
  Pacer unlimited(options(false, 1, 1.0, 0));
  unlimited.published(t0);
  EXPECT_TRUE(unlimited.rateSlot(t0 + milliseconds(1)));
}

TEST(InFlightGate, OpensWhenTheFrameInFlightBeforeIsDetected) {
  InFlightGate g(2, 1.0);
  g.startWaiting(t0);
  EXPECT_TRUE(g.open(0, t0));  // the first in_flight frames go at once
  EXPECT_TRUE(g.open(1, t0));
  EXPECT_TRUE(g.open(2, t0) == false);
  g.detected(0);
  EXPECT_TRUE(g.open(2, t0 + milliseconds(10)));
  g.detected(3);
  g.detected(1);  // late detections do not go back
  EXPECT_EQ(g.detectedSeq(), 3);
  EXPECT_TRUE(g.open(5, t0 + milliseconds(20)));
  EXPECT_FALSE(g.open(6, t0 + milliseconds(20)));
}

TEST(InFlightGate, TimesOutWithoutProgress) {
  InFlightGate g(1, 1.0);
  g.startWaiting(t0);
  EXPECT_FALSE(g.open(5, t0 + milliseconds(500)));
  g.detected(2);  // progress, though not enough: the timeout counts from here
  EXPECT_FALSE(g.open(5, t0 + milliseconds(900)));
  EXPECT_FALSE(g.open(5, t0 + milliseconds(1800)));
  EXPECT_TRUE(g.open(5, t0 + milliseconds(1900)));
  g.startWaiting(t0 + milliseconds(2000));
  EXPECT_FALSE(g.open(6, t0 + milliseconds(2500)));
}

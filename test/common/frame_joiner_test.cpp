// common's FrameJoiner: a frame joined with its segments (and detections) by seq
// and utime, in any arrival order, with bounded buffers; what cannot be joined
// is dropped and counted. The detector node joins frames + segments, the viewer
// frames + segments + detections.
#include <gtest/gtest.h>

#include <vector>

#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_joiner.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/segmentation.hpp"

namespace {

using rgbd::FrameJoinerOptions;
using TwoWay = rgbd::FrameJoiner<rgbd::RgbdFrame, rgbd::Segmentation>;
using ThreeWay = rgbd::FrameJoiner<rgbd::RgbdFrame, rgbd::Segmentation, rgbd::DetectionList>;

int64_t utimeOf(int64_t seq) { return 1000000 + seq * 33333; }

rgbd::RgbdFrame frame(int64_t seq) {
  rgbd::RgbdFrame f;
  f.seq = seq;
  f.utime = utimeOf(seq);
  return f;
}
rgbd::Segmentation segments(int64_t seq, int64_t utime_offset = 0) {
  rgbd::Segmentation s;
  s.seq = seq;
  s.utime = utimeOf(seq) + utime_offset;
  return s;
}
rgbd::DetectionList detections(int64_t seq) {
  rgbd::DetectionList d;
  d.seq = seq;
  d.utime = utimeOf(seq);
  return d;
}

FrameJoinerOptions capacities(size_t frames, size_t orphans) {
  FrameJoinerOptions o;
  o.frame_capacity = frames;
  o.orphan_capacity = orphans;
  return o;
}

FrameJoinerOptions allThree(size_t capacity = 8) {
  FrameJoinerOptions o = capacities(capacity, capacity);
  o.need_detections = true;
  return o;
}

// --- frames + segments (the detector node)

TEST(FrameJoiner, JoinsBySeqAndUtime) {
  TwoWay j(capacities(8, 2));
  EXPECT_FALSE(j.addFrame(frame(1)));
  EXPECT_FALSE(j.addFrame(frame(2)));
  auto joined = j.addSegments(segments(1));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->frame.seq, 1);
  ASSERT_TRUE(joined->segments);
  EXPECT_EQ(joined->segments->seq, 1);
  EXPECT_FALSE(joined->detections);  // not needed
  EXPECT_EQ(j.pendingFrames(), 1u);
  EXPECT_EQ(j.droppedFrames(), 0);
}

TEST(FrameJoiner, SameSeqOtherUtimeIsNotJoined) {
  TwoWay j(capacities(8, 2));
  j.addFrame(frame(5));
  EXPECT_FALSE(j.addSegments(segments(5, 1)));  // e.g. a restarted source reusing seq numbers
  EXPECT_EQ(j.pendingOrphans(), 1u);
  EXPECT_EQ(j.pendingFrames(), 1u);
}

TEST(FrameJoiner, FramesSkippedByTheSegmenterAreDroppedAndCounted) {
  TwoWay j(capacities(8, 2));
  for (int s = 1; s <= 5; ++s) j.addFrame(frame(s));
  ASSERT_TRUE(j.addSegments(segments(4)));  // the segmenter dropped 1..3
  EXPECT_EQ(j.droppedFrames(), 3);
  EXPECT_EQ(j.pendingFrames(), 1u);  // 5 still waits
  ASSERT_TRUE(j.addSegments(segments(5)));
  EXPECT_EQ(j.pendingFrames(), 0u);
}

TEST(FrameJoiner, BufferIsBoundedWhenSegmentsNeverArrive) {
  TwoWay j(capacities(4, 2));
  for (int s = 1; s <= 100; ++s) EXPECT_FALSE(j.addFrame(frame(s)));
  EXPECT_EQ(j.pendingFrames(), 4u);
  EXPECT_EQ(j.droppedFrames(), 96);
  EXPECT_FALSE(j.addSegments(segments(3)));  // its frame is long gone
  ASSERT_TRUE(j.addSegments(segments(99)));
  EXPECT_EQ(j.droppedFrames(), 96 + 2);  // 97 and 98 will never be joined
  EXPECT_EQ(j.droppedSegments(), 1);     // nor will segments 3
  EXPECT_EQ(j.pending(), 1u);            // 100 waits
}

TEST(FrameJoiner, SegmentsBeforeTheirFrameWaitBounded) {
  TwoWay j(capacities(8, 2));
  EXPECT_FALSE(j.addSegments(segments(7)));
  auto joined = j.addFrame(frame(7));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->frame.seq, 7);
  for (int s = 10; s < 20; ++s) EXPECT_FALSE(j.addSegments(segments(s)));
  EXPECT_EQ(j.pendingOrphans(), 2u);
  EXPECT_EQ(j.droppedSegments(), 8);
  // A frame joining segments 19 drops the waiting older ones (18).
  ASSERT_TRUE(j.addFrame(frame(19)));
  EXPECT_EQ(j.pendingOrphans(), 0u);
  EXPECT_EQ(j.droppedSegments(), 9);
}

TEST(FrameJoiner, OrderOfArrivalDoesNotChangeWhatIsJoined) {
  // Replay at any speed: interleavings differ, the joined pairs do not.
  TwoWay a(capacities(8, 2)), b(capacities(8, 2));
  std::vector<int64_t> ja, jb;
  for (int s = 1; s <= 6; ++s) {
    a.addFrame(frame(s));
    if (auto j = a.addSegments(segments(s))) ja.push_back(j->frame.seq);
  }
  for (int s = 1; s <= 6; ++s) b.addFrame(frame(s));
  for (int s = 1; s <= 6; ++s)
    if (auto j = b.addSegments(segments(s))) jb.push_back(j->frame.seq);
  EXPECT_EQ(ja, (std::vector<int64_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(ja, jb);
}

TEST(FrameJoiner, ARestartedSourceIsNotStuckBehindTheOldOne) {
  // The old run's frames 50..57 wait; the new run starts over at seq 0 with later
  // capture times: its frames join, and the old ones leave the buffer by arrival order.
  TwoWay j(capacities(8, 2));
  for (int s = 50; s < 58; ++s) j.addFrame(frame(s));
  for (int s = 0; s < 8; ++s) {
    rgbd::RgbdFrame f = frame(s);
    f.utime += 10000000;
    rgbd::Segmentation g = segments(s, 10000000);
    EXPECT_FALSE(j.addFrame(f));
    ASSERT_TRUE(j.addSegments(g)) << s;
  }
  EXPECT_EQ(j.droppedFrames(), 1);  // evicted by the first new frame; the rest still wait
  EXPECT_EQ(j.pendingFrames(), 7u);
}

// --- frames + segments + detections (the viewer)

TEST(FrameJoiner, JoinsThreePartsInAnyOrder) {
  ThreeWay j(allThree());
  EXPECT_FALSE(j.addDetections(detections(1)));
  EXPECT_FALSE(j.addFrame(frame(1)));
  const auto joined = j.addSegments(segments(1));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->frame.seq, 1);
  ASSERT_TRUE(joined->segments && joined->detections);
  EXPECT_EQ(joined->segments->seq, 1);
  EXPECT_EQ(joined->detections->seq, 1);
  EXPECT_EQ(j.pending(), 0u);
  EXPECT_EQ(j.dropped(), 0);
}

TEST(FrameJoiner, InterleavedStreamsJoinEachFrame) {
  ThreeWay j(allThree());
  int joined = 0;
  // Frames run two ahead of segments, segments one ahead of detections.
  for (int64_t s = 1; s <= 10; ++s) {
    joined += bool(j.addFrame(frame(s)));
    if (s > 2) joined += bool(j.addSegments(segments(s - 2)));
    if (s > 3) joined += bool(j.addDetections(detections(s - 3)));
  }
  EXPECT_EQ(joined, 7);
  EXPECT_EQ(j.dropped(), 0);
}

TEST(FrameJoiner, OlderIncompleteFramesAreDroppedWhenANewerOneCompletes) {
  ThreeWay j(allThree());
  j.addFrame(frame(1));  // the segmenter skipped frames 1 and 2
  j.addFrame(frame(2));
  j.addFrame(frame(3));
  j.addSegments(segments(3));
  ASSERT_TRUE(j.addDetections(detections(3)));
  EXPECT_EQ(j.dropped(), 2);
  EXPECT_EQ(j.droppedFrames(), 2);
  EXPECT_EQ(j.pending(), 0u);
}

TEST(FrameJoiner, ThreeWayBufferIsBounded) {
  ThreeWay j(allThree(3));
  for (int64_t s = 1; s <= 10; ++s) j.addFrame(frame(s));
  EXPECT_EQ(j.pending(), 3u);
  EXPECT_EQ(j.dropped(), 7);
  j.addSegments(segments(9));
  EXPECT_TRUE(j.addDetections(detections(9)));  // 9 was still waiting
  EXPECT_EQ(j.dropped(), 8);                    // 8 overtaken; 10 still waits
  EXPECT_EQ(j.pending(), 1u);
}

TEST(FrameJoiner, PartsNotNeededAreNotAwaited) {
  FrameJoinerOptions o = allThree();
  o.need_detections = false;
  ThreeWay j(o);
  EXPECT_FALSE(j.addDetections(detections(1)));  // ignored
  EXPECT_EQ(j.pending(), 0u);
  EXPECT_FALSE(j.addFrame(frame(1)));
  const auto joined = j.addSegments(segments(1));
  ASSERT_TRUE(joined);
  EXPECT_FALSE(joined->detections);
  o.need_segments = false;
  ThreeWay frames_only(o);
  EXPECT_TRUE(frames_only.addFrame(frame(4)));
}

}  // namespace

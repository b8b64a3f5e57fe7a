// Joining frames, segments and detections by seq, in any arrival order, with a bounded buffer.
#include <gtest/gtest.h>

#include "rgbd/viewer/frame_joiner.hpp"

using namespace rgbd;
using namespace rgbd::viewer;

namespace {
RgbdFrame frame(int64_t seq) {
  RgbdFrame f;
  f.seq = seq;
  return f;
}
Segmentation segments(int64_t seq) {
  Segmentation s;
  s.seq = seq;
  return s;
}
DetectionList detections(int64_t seq) {
  DetectionList d;
  d.seq = seq;
  return d;
}
}  // namespace

TEST(FrameJoiner, JoinsInAnyOrder) {
  FrameJoiner j;
  EXPECT_FALSE(j.addDetections(detections(1)));
  EXPECT_FALSE(j.addFrame(frame(1)));
  const auto joined = j.addSegments(segments(1));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->frame.seq, 1);
  ASSERT_TRUE(joined->segmentation && joined->detections);
  EXPECT_EQ(joined->segmentation->seq, 1);
  EXPECT_EQ(j.pending(), 0u);
  EXPECT_EQ(j.dropped(), 0);
}

TEST(FrameJoiner, InterleavedStreamsJoinEachSeq) {
  FrameJoiner j;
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

TEST(FrameJoiner, OlderIncompleteSeqsAreDroppedWhenANewerOneCompletes) {
  FrameJoiner j;
  j.addFrame(frame(1));  // the segmenter skipped frames 1 and 2
  j.addFrame(frame(2));
  j.addFrame(frame(3));
  j.addSegments(segments(3));
  ASSERT_TRUE(j.addDetections(detections(3)));
  EXPECT_EQ(j.dropped(), 2);
  EXPECT_EQ(j.pending(), 0u);
}

TEST(FrameJoiner, BufferIsBounded) {
  FrameJoiner::Options o;
  o.capacity = 3;
  FrameJoiner j(o);
  for (int64_t s = 1; s <= 10; ++s) j.addFrame(frame(s));
  EXPECT_EQ(j.pending(), 3u);
  EXPECT_EQ(j.dropped(), 7);
  j.addSegments(segments(9));
  EXPECT_TRUE(j.addDetections(detections(9)));  // 9 was still waiting
  EXPECT_EQ(j.dropped(), 8);                    // 8 overtaken; 10 still waits
  EXPECT_EQ(j.pending(), 1u);
}

TEST(FrameJoiner, PartsNotRequiredAreNotAwaited) {
  FrameJoiner::Options o;
  o.need_detections = false;
  FrameJoiner j(o);
  EXPECT_FALSE(j.addDetections(detections(1)));  // ignored
  EXPECT_FALSE(j.addFrame(frame(1)));
  const auto joined = j.addSegments(segments(1));
  ASSERT_TRUE(joined);
  EXPECT_FALSE(joined->detections);
  o.need_segments = false;
  FrameJoiner frames_only(o);
  EXPECT_TRUE(frames_only.addFrame(frame(4)));
}

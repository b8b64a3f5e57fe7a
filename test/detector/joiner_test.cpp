// The frame/segments join of the detector node, as a plain library.
#include <gtest/gtest.h>

#include "rgbd/frame_codec.hpp"
#include "rgbd/hog_detector/frame_joiner.hpp"
#include "rgbd/segmentation.hpp"

namespace {

using Joiner = rgbd::FrameJoiner<rgbd::RgbdFrame, rgbd::Segmentation>;

rgbd::RgbdFrame frame(int64_t seq) {
  rgbd::RgbdFrame f;
  f.seq = seq;
  f.utime = 1000000 + seq * 33333;
  return f;
}
rgbd::Segmentation segments(int64_t seq, int64_t utime_offset = 0) {
  rgbd::Segmentation s;
  s.seq = seq;
  s.utime = 1000000 + seq * 33333 + utime_offset;
  return s;
}

TEST(FrameJoiner, JoinsBySeqAndUtime) {
  Joiner j(8, 2);
  EXPECT_FALSE(j.addFrame(frame(1)));
  EXPECT_FALSE(j.addFrame(frame(2)));
  auto joined = j.addSegments(segments(1));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->frame.seq, 1);
  EXPECT_EQ(joined->segments.seq, 1);
  EXPECT_EQ(j.pendingFrames(), 1u);
  EXPECT_EQ(j.droppedFrames(), 0);
}

TEST(FrameJoiner, SameSeqOtherUtimeIsNotJoined) {
  Joiner j(8, 2);
  j.addFrame(frame(5));
  EXPECT_FALSE(j.addSegments(segments(5, 1)));  // e.g. a restarted source reusing seq numbers
  EXPECT_EQ(j.pendingSegments(), 1u);
}

TEST(FrameJoiner, FramesSkippedByTheSegmenterAreDroppedAndCounted) {
  Joiner j(8, 2);
  for (int s = 1; s <= 5; ++s) j.addFrame(frame(s));
  ASSERT_TRUE(j.addSegments(segments(4)));  // the segmenter dropped 1..3
  EXPECT_EQ(j.droppedFrames(), 3);
  EXPECT_EQ(j.pendingFrames(), 1u);  // 5 still waits
  ASSERT_TRUE(j.addSegments(segments(5)));
  EXPECT_EQ(j.pendingFrames(), 0u);
}

TEST(FrameJoiner, BufferIsBoundedWhenSegmentsNeverArrive) {
  Joiner j(4, 2);
  for (int s = 1; s <= 100; ++s) EXPECT_FALSE(j.addFrame(frame(s)));
  EXPECT_EQ(j.pendingFrames(), 4u);
  EXPECT_EQ(j.droppedFrames(), 96);
  EXPECT_FALSE(j.addSegments(segments(3)));  // its frame is long gone
  ASSERT_TRUE(j.addSegments(segments(99)));
  EXPECT_EQ(j.droppedFrames(), 96 + 2);  // 97 and 98 will never be joined
}

TEST(FrameJoiner, SegmentsBeforeTheirFrameWaitBounded) {
  Joiner j(8, 2);
  EXPECT_FALSE(j.addSegments(segments(7)));
  auto joined = j.addFrame(frame(7));
  ASSERT_TRUE(joined);
  EXPECT_EQ(joined->frame.seq, 7);
  for (int s = 10; s < 20; ++s) EXPECT_FALSE(j.addSegments(segments(s)));
  EXPECT_EQ(j.pendingSegments(), 2u);
  EXPECT_EQ(j.droppedSegments(), 8);
  // A frame joining segments 19 drops the waiting older ones (18).
  ASSERT_TRUE(j.addFrame(frame(19)));
  EXPECT_EQ(j.pendingSegments(), 0u);
  EXPECT_EQ(j.droppedSegments(), 9);
}

TEST(FrameJoiner, OrderOfArrivalDoesNotChangeWhatIsJoined) {
  // Replay at any speed: interleavings differ, the joined pairs do not.
  Joiner a(8, 2), b(8, 2);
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

}  // namespace

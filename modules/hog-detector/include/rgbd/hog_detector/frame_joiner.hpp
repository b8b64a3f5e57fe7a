#pragma once
// Joins a frame and the segments computed from it (same seq and utime), as the
// detector node receives them on two channels. Frames arrive first; a bounded
// buffer holds the frames that wait for their segments, and a smaller one the
// segments whose frame has not arrived (or was lost). What cannot be joined is
// dropped and counted. Works on any types with `seq` and `utime` members
// (rgbd::frame_t + rgbd::segment_list_t in the node, RgbdFrame + Segmentation in tests).
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

namespace rgbd {

template <class Frame, class Segments>
class FrameJoiner {
 public:
  struct Joined {
    Frame frame;
    Segments segments;
  };

  /// frame_capacity: frames kept waiting (>= 1); segment_capacity: segments kept waiting (>= 1).
  explicit FrameJoiner(size_t frame_capacity = 8, size_t segment_capacity = 2)
      : frame_capacity_(frame_capacity < 1 ? 1 : frame_capacity),
        segment_capacity_(segment_capacity < 1 ? 1 : segment_capacity) {}

  /// A new frame; returns the pair when its segments were already waiting.
  std::optional<Joined> addFrame(Frame frame) {
    for (auto it = segments_.begin(); it != segments_.end(); ++it)
      if (same(frame, *it)) {
        Joined j{std::move(frame), std::move(*it)};
        segments_.erase(it);
        dropSegmentsOlderThan(j.frame);
        return j;
      }
    frames_.push_back(std::move(frame));
    while (frames_.size() > frame_capacity_) {
      frames_.pop_front();
      ++dropped_frames_;
    }
    return std::nullopt;
  }

  /// New segments; returns the pair when their frame is waiting. Frames older than
  /// the joined one (smaller seq and utime) will never get segments and are dropped.
  std::optional<Joined> addSegments(Segments segments) {
    for (auto it = frames_.begin(); it != frames_.end(); ++it)
      if (same(*it, segments)) {
        Joined j{std::move(*it), std::move(segments)};
        frames_.erase(it);
        for (auto f = frames_.begin(); f != frames_.end();)
          if (f->seq < j.frame.seq && f->utime < j.frame.utime) {
            f = frames_.erase(f);
            ++dropped_frames_;
          } else {
            ++f;
          }
        return j;
      }
    segments_.push_back(std::move(segments));
    while (segments_.size() > segment_capacity_) {
      segments_.pop_front();
      ++dropped_segments_;
    }
    return std::nullopt;
  }

  size_t pendingFrames() const { return frames_.size(); }
  size_t pendingSegments() const { return segments_.size(); }
  int64_t droppedFrames() const { return dropped_frames_; }
  int64_t droppedSegments() const { return dropped_segments_; }

 private:
  static bool same(const Frame& f, const Segments& s) { return f.seq == s.seq && f.utime == s.utime; }
  void dropSegmentsOlderThan(const Frame& f) {
    for (auto s = segments_.begin(); s != segments_.end();)
      if (s->seq < f.seq && s->utime < f.utime) {
        s = segments_.erase(s);
        ++dropped_segments_;
      } else {
        ++s;
      }
  }

  size_t frame_capacity_, segment_capacity_;
  std::deque<Frame> frames_;
  std::deque<Segments> segments_;
  int64_t dropped_frames_ = 0, dropped_segments_ = 0;
};

}  // namespace rgbd

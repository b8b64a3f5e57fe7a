#pragma once
// Joins a frame with the segments and detections computed from it. They come on
// different channels from different processes, out of step; a part belongs to the
// frame with the same seq and utime (a restarted source reuses seq numbers, a
// looped recording reuses capture times, never both). Bounded buffers wait for
// the missing parts; what cannot be joined is dropped and counted.
//
// Works on any types with `seq` and `utime` members: the messages themselves in
// hog-detector and rgbd-viewer, so that only the frames used are decoded.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <list>
#include <optional>
#include <utility>

namespace rgbd {

/// The absent third part of a joiner that joins frames and segments only.
struct NoDetections {
  int64_t seq = 0, utime = 0;
};

struct FrameJoinerOptions {
  bool need_segments = true;     ///< a frame waits for its segments
  bool need_detections = false;  ///< a frame waits for its detections (parts not needed are ignored)
  size_t frame_capacity = 8;     ///< frames waiting at once (>= 1); one more drops the earliest
  size_t orphan_capacity = 2;    ///< segments / detections waiting for their frame (>= 1)
};

template <class Frame, class Segments, class Detections = NoDetections>
class FrameJoiner {
 public:
  /// One frame with its parts (a part that was not needed is absent).
  struct Joined {
    Frame frame;
    std::optional<Segments> segments;
    std::optional<Detections> detections;
  };

  explicit FrameJoiner(FrameJoinerOptions options = {}) : options_(options) {
    options_.frame_capacity = std::max<size_t>(1, options_.frame_capacity);
    options_.orphan_capacity = std::max<size_t>(1, options_.orphan_capacity);
  }

  /// Each returns the joined frame this part completed, if it completed one.
  /// Completing a frame gives up on every waiting entry older than it (smaller
  /// seq and smaller utime): the pipeline keeps order, so their parts will never come.
  std::optional<Joined> addFrame(Frame frame) {
    const int64_t seq = frame.seq, utime = frame.utime;
    return add(seq, utime, [&](Entry& e) { e.frame = std::move(frame); });
  }
  std::optional<Joined> addSegments(Segments segments) {
    if (!options_.need_segments) return std::nullopt;
    const int64_t seq = segments.seq, utime = segments.utime;
    return add(seq, utime, [&](Entry& e) { e.segments = std::move(segments); });
  }
  std::optional<Joined> addDetections(Detections detections) {
    if (!options_.need_detections) return std::nullopt;
    const int64_t seq = detections.seq, utime = detections.utime;
    return add(seq, utime, [&](Entry& e) { e.detections = std::move(detections); });
  }

  /// (seq, utime) pairs waiting: all, those with their frame, those without.
  size_t pending() const { return entries_.size(); }
  size_t pendingFrames() const { return countWithFrame(true); }
  size_t pendingOrphans() const { return countWithFrame(false); }
  /// Given up on so far (evicted or overtaken): (seq, utime) pairs, and the parts they held.
  int64_t dropped() const { return dropped_; }
  int64_t droppedFrames() const { return dropped_frames_; }
  int64_t droppedSegments() const { return dropped_segments_; }
  int64_t droppedDetections() const { return dropped_detections_; }
  const FrameJoinerOptions& options() const { return options_; }

 private:
  struct Entry {
    int64_t seq, utime;
    std::optional<Frame> frame;
    std::optional<Segments> segments;
    std::optional<Detections> detections;
  };
  using Iterator = typename std::list<Entry>::iterator;

  template <class Set>
  std::optional<Joined> add(int64_t seq, int64_t utime, Set set) {
    auto it = std::find_if(entries_.begin(), entries_.end(),
                           [&](const Entry& e) { return e.seq == seq && e.utime == utime; });
    if (it == entries_.end()) it = entries_.insert(entries_.end(), Entry{seq, utime, {}, {}, {}});
    set(*it);
    if (!complete(*it)) {
      bound();
      return std::nullopt;
    }
    Joined joined{std::move(*it->frame), std::move(it->segments), std::move(it->detections)};
    entries_.erase(it);
    for (auto e = entries_.begin(); e != entries_.end();)
      e = (e->seq < seq && e->utime < utime) ? drop(e) : std::next(e);
    return joined;
  }

  bool complete(const Entry& e) const {
    return e.frame && (!options_.need_segments || e.segments) && (!options_.need_detections || e.detections);
  }

  // Entries wait in order of arrival; over capacity, the earliest of its kind goes.
  void bound() {
    for (const bool with_frame : {true, false}) {
      const size_t capacity = with_frame ? options_.frame_capacity : options_.orphan_capacity;
      while (countWithFrame(with_frame) > capacity)
        drop(std::find_if(entries_.begin(), entries_.end(),
                          [&](const Entry& e) { return e.frame.has_value() == with_frame; }));
    }
  }

  Iterator drop(Iterator e) {
    ++dropped_;
    dropped_frames_ += e->frame.has_value();
    dropped_segments_ += e->segments.has_value();
    dropped_detections_ += e->detections.has_value();
    return entries_.erase(e);
  }

  size_t countWithFrame(bool with_frame) const {
    return static_cast<size_t>(std::count_if(entries_.begin(), entries_.end(),
                                             [&](const Entry& e) { return e.frame.has_value() == with_frame; }));
  }

  FrameJoinerOptions options_;
  std::list<Entry> entries_;
  int64_t dropped_ = 0, dropped_frames_ = 0, dropped_segments_ = 0, dropped_detections_ = 0;
};

}  // namespace rgbd

#pragma once
// The LCM side of rgbd-viewer: subscribes frames, segments and detections,
// joins them by seq and utime and writes one panel PNG per Nth joined frame (or shows it
// in a HighGUI window). Kept out of main.cpp so tests drive it in-process over memq://.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_joiner.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/lcm_node.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/viewer/render.hpp"

namespace rgbd::viewer {

/// A frame with its segments and detections (each absent when its channel is off), as
/// messages: only the Nth joined frame is decoded (a JPEG, the depth and the label image
/// cost ~3 ms a frame that --every 15 would throw away 14 times).
using ViewerJoiner = FrameJoiner<frame_t, segment_list_t, detection_list_t>;
using JoinedFrame = ViewerJoiner::Joined;

struct ViewerNodeOptions {
  std::string frame_channel = kFrameChannel;
  std::string segments_channel = kSegmentsChannel;      ///< "" = do not wait for segments
  std::string detections_channel = kDetectionsChannel;  ///< "" = do not wait for detections
  int queue = 4;              ///< messages LCM queues per channel before it drops old ones
  int join_buffer = 8;        ///< frames waiting for their missing parts (and as many parts waiting for their frame)
  std::string out_dir = "rgbd-viewer-out";
  int every = 1;              ///< render every Nth joined frame
  bool display = false;       ///< HighGUI window instead of PNG files
  int64_t max_frames = 0;     ///< stop after rendering this many (0 = never)
  std::vector<std::string> panels{"overlay", "labels", "cloud"};
  /// A sequence folder with labels.csv: its boxes are drawn (dashed green) on the
  /// frame whose utime is within 20 ms of a labelled timestamp ("" = none).
  std::string truth_folder;
  PanelOptions panel;
};

/// Adds the viewer's options (channels, output, views, 3-D viewpoint) to `app`.
void addViewerOptions(CLI::App& app, ViewerNodeOptions& options);

/// A reason when the options cannot work ("" when they can); --display without DISPLAY is one.
std::string problem(const ViewerNodeOptions& options);

class ViewerNode {
 public:
  /// Subscribes on `node` and creates the output folder; throws std::runtime_error saying why it cannot.
  ViewerNode(LcmNode& node, ViewerNodeOptions options);
  ~ViewerNode();

  int64_t joined() const { return joined_; }
  int64_t rendered() const { return rendered_; }
  const std::string& lastWritten() const { return last_written_; }
  const ViewerJoiner& joiner() const { return joiner_; }
  /// True once max_frames panels were rendered.
  bool done() const { return options_.max_frames > 0 && rendered_ >= options_.max_frames; }

  /// Lets the window repaint and reads its keys (q or Esc stops the node) even
  /// while no frames come; does nothing without --display.
  void pollWindow();

  /// Spins `node` until it is stopped (signal, q/Esc, --max-frames), then sends a
  /// last heartbeat and logs the counts; returns the exit code.
  int run();

  /// The PNG path of frame `seq` in the output folder.
  std::string pngPath(int64_t seq) const;

 private:
  void handle(std::optional<JoinedFrame> joined);
  const std::vector<BoxLabel>& truthFor(int64_t utime) const;

  LcmNode& node_;
  ViewerNodeOptions options_;
  ViewerJoiner joiner_;
  int64_t joined_ = 0, rendered_ = 0, dropped_reported_ = 0;
  std::string last_written_;
  std::map<int64_t, std::vector<BoxLabel>> truth_;  // by capture time, microseconds
  bool window_open_ = false;
};

}  // namespace rgbd::viewer

#include "rgbd/viewer/viewer_node.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>
#include <stdexcept>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/segment_list_t.hpp"

namespace rgbd::viewer {
namespace {
constexpr const char* kWindow = "rgbd-viewer";
}

void addViewerOptions(CLI::App& app, ViewerNodeOptions& o) {
  app.add_option("--frame-channel", o.frame_channel, "channel of rgbd::frame_t")->capture_default_str();
  app.add_option("--segments-channel", o.segments_channel,
                 "channel of rgbd::segment_list_t (\"\" = show frames without segments)")
      ->capture_default_str();
  app.add_option("--detections-channel", o.detections_channel,
                 "channel of rgbd::detection_list_t (\"\" = show frames without detections)")
      ->capture_default_str();
  app.add_option("--queue", o.queue, "messages queued per channel before old ones are dropped")
      ->check(CLI::Range(1, 30))
      ->capture_default_str();
  app.add_option("--join-buffer", o.join_buffer, "frames waiting at once for their segments and detections")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--out", o.out_dir, "folder of the PNGs (frame_<seq>.png), created if missing")
      ->capture_default_str();
  app.add_option("--every", o.every, "render every Nth joined frame")->check(CLI::Range(1, 1000000))->capture_default_str();
  app.add_flag("--display", o.display, "show a HighGUI window (needs X; q or Esc quits) instead of writing PNGs");
  app.add_option("--max-frames", o.max_frames, "exit after rendering this many panels (0 = run until stopped)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--panels", o.panels, "views of a panel, left to right")
      ->check(CLI::IsMember({"overlay", "labels", "cloud"}))
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--truth", o.truth_folder,
                 "sequence folder whose labels.csv boxes are drawn dashed green (matched by capture time)");
  app.add_option("--caption", o.panel.caption, "caption strip on top (seq, segments, best detection)")
      ->capture_default_str();
  CloudViewOptions& v = o.panel.cloud_options;
  app.add_option("--view-yaw", v.yaw_deg, "3-D view: degrees about the vertical (positive = viewpoint to the right)")
      ->check(CLI::Range(-180.0, 180.0))
      ->capture_default_str();
  app.add_option("--view-pitch", v.pitch_deg, "3-D view: degrees of elevation (positive = raised, looking down)")
      ->check(CLI::Range(-89.0, 89.0))
      ->capture_default_str();
  app.add_option("--view-distance", v.distance, "3-D view: metres to the scene centre (0 = as far as the camera)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--view-width", v.width, "3-D view: pixels (0 = the frame's width)")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app.add_option("--view-height", v.height, "3-D view: pixels (0 = the frame's height)")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app.add_option("--point-step", v.point_step, "3-D view: back-project every Nth pixel (1 = all)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--sphere-radius", v.sphere_radius, "3-D view: metres, the best detection's red sphere")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--show-unsegmented", v.show_unsegmented, "3-D view: draw unsegmented points in grey")
      ->capture_default_str();
}

std::string problem(const ViewerNodeOptions& o) {
  if (o.frame_channel.empty()) return "--frame-channel must not be empty";
  if (o.display) {
    const char* display = std::getenv("DISPLAY");
    if (display == nullptr || *display == '\0')
      return "--display needs an X display but DISPLAY is not set (drop --display to write PNGs into --out)";
  } else if (o.out_dir.empty()) {
    return "--out must name a folder";
  }
  return "";
}

ViewerNode::ViewerNode(LcmNode& node, ViewerNodeOptions options)
    : node_(node),
      options_(std::move(options)),
      joiner_(FrameJoinerOptions{!options_.segments_channel.empty(), !options_.detections_channel.empty(),
                                 size_t(std::max(1, options_.join_buffer)), size_t(std::max(1, options_.join_buffer))}) {
  if (const std::string why = problem(options_); !why.empty()) throw std::runtime_error(why);
  options_.every = std::max(1, options_.every);
  PanelOptions& p = options_.panel;
  p.overlay = p.labels = p.cloud = false;
  for (const std::string& name : options_.panels) {
    if (name == "overlay") p.overlay = true;
    else if (name == "labels") p.labels = true;
    else if (name == "cloud") p.cloud = true;
    else throw std::runtime_error("unknown panel '" + name + "' (overlay, labels, cloud)");
  }
  if (!options_.truth_folder.empty()) {
    const SequenceFolder folder = SequenceFolder::open(options_.truth_folder);  // throws with the reason
    if (!folder.hasLabels()) throw std::runtime_error("--truth " + options_.truth_folder + " has no labels.csv");
    for (size_t i = 0; i < folder.size(); ++i)
      if (!folder.labels(i).empty())
        truth_[static_cast<int64_t>(std::llround(folder.timestamp(i) * 1e6))] = folder.labels(i);
  }
  if (options_.display) {
    cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE);  // throws cv::Exception when HighGUI has no backend
    window_open_ = true;
  } else {
    std::error_code ec;
    std::filesystem::create_directories(options_.out_dir, ec);
    if (ec || !std::filesystem::is_directory(options_.out_dir))
      throw std::runtime_error("cannot create output folder '" + options_.out_dir + "': " + ec.message());
  }

  node_.subscribe<frame_t>(
      options_.frame_channel, [this](const frame_t& msg) { handle(joiner_.addFrame(msg)); }, options_.queue);
  // Gaps on these channels are the frame channel's gaps again: count them once, there.
  if (!options_.segments_channel.empty())
    node_.subscribe<segment_list_t>(
        options_.segments_channel,
        [this](const segment_list_t& msg) { handle(joiner_.addSegments(msg)); }, options_.queue, false);
  if (!options_.detections_channel.empty())
    node_.subscribe<detection_list_t>(
        options_.detections_channel,
        [this](const detection_list_t& msg) { handle(joiner_.addDetections(msg)); }, options_.queue, false);
}

ViewerNode::~ViewerNode() {
  if (window_open_) cv::destroyWindow(kWindow);
}

const std::vector<BoxLabel>& ViewerNode::truthFor(int64_t utime) const {
  static const std::vector<BoxLabel> kNone;
  constexpr int64_t kTolerance = 20000;  // microseconds; TUM frames are 33 ms apart
  auto it = truth_.lower_bound(utime - kTolerance);
  if (it == truth_.end() || it->first > utime + kTolerance) return kNone;
  const auto next = std::next(it);  // the nearer of two candidates
  if (next != truth_.end() && next->first <= utime + kTolerance &&
      std::llabs(next->first - utime) < std::llabs(it->first - utime))
    return next->second;
  return it->second;
}

void ViewerNode::pollWindow() {
  if (!window_open_) return;
  const int key = cv::waitKey(1);
  if (key == 'q' || key == 27) LcmNode::requestStop();
}

int ViewerNode::run() {
  while (node_.ok()) {
    node_.spinOnce(window_open_ ? 30 : 100);
    pollWindow();
  }
  node_.publishStatus();
  const NodeCounters& c = node_.counters();
  spdlog::info("rgbd-viewer: stopping; received {}, joined {}, rendered {}, dropped {}, rejected {}", c.received,
               joined_, rendered_, c.dropped, c.rejected);
  return 0;
}

std::string ViewerNode::pngPath(int64_t seq) const {
  char name[48];
  std::snprintf(name, sizeof(name), "frame_%06lld.png", static_cast<long long>(seq));
  return (std::filesystem::path(options_.out_dir) / name).string();
}

void ViewerNode::handle(std::optional<JoinedFrame> joined) {
  if (const int64_t d = joiner_.dropped() - dropped_reported_; d > 0) {
    node_.countDropped(d);
    dropped_reported_ = joiner_.dropped();
  }
  if (!joined) return;
  if (joined_++ % options_.every != 0 || done()) return;
  // Called from LCM's C callback: nothing may escape from here.
  RgbdFrame frame;
  std::optional<Segmentation> segments;
  std::optional<DetectionList> detections;
  const std::string* channel = &options_.frame_channel;
  try {  // the messages were validated on receipt; what still fails to decode is rejected
    frame = decodeFrame(joined->frame);
    channel = &options_.segments_channel;
    if (joined->segments) segments = fromMessage(*joined->segments);
    channel = &options_.detections_channel;
    if (joined->detections) detections = fromMessage(*joined->detections);
  } catch (const std::exception& e) {
    node_.reject(*channel, "frame " + std::to_string(joined->frame.seq) + ": " + e.what());
    return;
  }
  try {
    const cv::Mat panel = toBgr(renderPanel(frame, segments ? &*segments : nullptr, detections ? &*detections : nullptr,
                                            truthFor(frame.utime), options_.panel));
    if (options_.display) {
      cv::imshow(kWindow, panel);
      pollWindow();
    } else {
      const std::string path = pngPath(joined->frame.seq);
      if (!cv::imwrite(path, panel, {cv::IMWRITE_PNG_COMPRESSION, 1})) {  // fast; these are previews
        node_.reportError("cannot write " + path);
        return;
      }
      last_written_ = path;
    }
    ++rendered_;
  } catch (const std::exception& e) {
    node_.reportError("rendering frame " + std::to_string(joined->frame.seq) + ": " + e.what());
    return;
  }
  if (done()) LcmNode::requestStop();
}

}  // namespace rgbd::viewer

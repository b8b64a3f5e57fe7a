#pragma once
// RGB-D sequences in the TUM RGB-D layout, the project's exchange format for
// public datasets and its own generated scenes:
//   SEQ/rgb/<t>.png  SEQ/depth/<t>.png (16-bit, metres = value / depth_scale)
//   SEQ/rgb.txt SEQ/depth.txt ('# ' comments, then 'timestamp filename')
//   SEQ/camera.yaml (fx, fy, cx, cy, width, height, depth_scale)
//   SEQ/labels.csv (optional: timestamp,x_min,y_min,x_max,y_max,label; max inclusive)
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/camera_model.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd {

/// A labelled axis-aligned box on a frame's pixel grid.
struct BoxLabel {
  cv::Rect box;        ///< x_min, y_min, width = x_max - x_min + 1, height likewise
  std::string label;   ///< e.g. "backpack"
};

class SequenceFolder {
 public:
  /// Reads the lists and camera.yaml and checks every listed file exists; throws
  /// std::runtime_error with a one-line reason naming the file and line otherwise.
  /// Colour and depth are associated by nearest timestamp within `max_dt` seconds.
  static SequenceFolder open(const std::string& path, double max_dt = 0.02);

  const std::string& path() const { return path_; }
  /// The folder's own name, e.g. "seg01-far".
  std::string name() const;
  const CameraModel& camera() const { return camera_; }
  double depthScale() const { return depth_scale_; }
  size_t size() const { return frames_.size(); }
  /// Colour frames without a depth frame within max_dt (left out of the sequence).
  size_t unmatched() const { return unmatched_; }
  bool hasLabels() const { return has_labels_; }

  /// Capture time of frame i (its colour image), seconds.
  double timestamp(size_t i) const { return frames_.at(i).timestamp; }
  /// The frame's file stem, e.g. "1305031102.175304" (names outputs after the frame).
  std::string frameName(size_t i) const;
  /// Loads frame i (colour RGB, depth in mm); throws std::runtime_error naming the file.
  RgbdFrame load(size_t i) const;
  /// The labelled boxes of frame i (empty when none or no labels.csv).
  const std::vector<BoxLabel>& labels(size_t i) const { return frames_.at(i).labels; }

 private:
  struct Entry {
    double timestamp = 0;
    std::string rgb, depth;
    std::vector<BoxLabel> labels;
  };
  std::string path_;
  CameraModel camera_;
  double depth_scale_ = 5000.0;
  std::vector<Entry> frames_;
  size_t unmatched_ = 0;
  bool has_labels_ = false;
};

/// Writes a sequence folder; the lists and labels are written by close() (or the destructor).
class SequenceWriter {
 public:
  /// Creates path/, path/rgb, path/depth; throws std::runtime_error when it cannot.
  SequenceWriter(const std::string& path, const CameraModel& camera, double depth_scale = 5000.0);
  ~SequenceWriter();
  SequenceWriter(const SequenceWriter&) = delete;
  SequenceWriter& operator=(const SequenceWriter&) = delete;

  /// Writes one frame (colour RGB, depth mm) taken at `timestamp` seconds, with its labels.
  void write(const RgbdFrame& frame, double timestamp, const std::vector<BoxLabel>& labels = {});
  void close();

 private:
  std::string path_;
  CameraModel camera_;
  double depth_scale_;
  std::string rgb_list_, depth_list_, label_rows_;
  bool closed_ = false;
};

/// "1305031102.175304"-style name of a timestamp (6 decimals), as the files are named.
std::string timestampName(double seconds);

}  // namespace rgbd

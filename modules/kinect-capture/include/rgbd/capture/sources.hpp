#pragma once
// The concrete sources behind openSource(); usable directly by tests and tools.
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/capture/frame_source.hpp"
#include "rgbd/sequence_folder.hpp"

namespace rgbd::capture {

// ---- OpenNI2 (devices and .oni recordings) ---------------------------------

/// An OpenNI2 device or recording: depth registered to colour and frame sync
/// switched on where the device supports them; one frame per matched pair of
/// depth and colour frames. Intrinsics come from the colour stream's field of
/// view when it reports one, else from options.camera (scaled to the resolution).
class OpenNI2Source : public FrameSource {
 public:
  /// `uri`: a device URI ("" = any device, "Dummy") or the path of an .oni file.
  OpenNI2Source(const std::string& uri, const SourceOptions& options);
  ~OpenNI2Source() override;
  bool next(RgbdFrame& frame) override;
  std::string name() const override;
  bool live() const override;
  int64_t skipped() const override;
  /// Whether the intrinsics came from the device's field of view.
  bool intrinsicsFromDevice() const;
  /// Frames in the recording (0 for a live device).
  int recordedFrames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Records at least `frames` depth+colour frames of OpenNI2 device `uri` to `path` with
/// openni::Recorder (lossless), then, with `make_playable`, adds what OpenNI 2.2's
/// player needs (addOniCropping). Throws SourceError.
void recordOpenNI2(const std::string& uri, const std::string& path, int frames, bool make_playable = true);

/// True when every depth/colour node of the .oni file carries an xnCropping property.
/// OpenNI 2.2's file player silently drops every frame of a node without one
/// (PlayerStream::OnNewDataCallback returns when the property is missing), and
/// openni::Recorder writes it only for drivers that report cropping, which
/// DummyDevice does not. Throws SourceError when the file is not an ONI file.
bool oniHasCropping(const std::string& path);

/// Adds "cropping disabled" to every node of the file that lacks it, in place,
/// by rewriting its xnIsGenerating record (an OpenNI 1.x-only property of the
/// same record size) as xnCropping. Returns the nodes patched; throws SourceError.
int addOniCropping(const std::string& path);

// ---- libfreenect (Microsoft Kinect v1) --------------------------------------

/// A Kinect v1 through libfreenect: 640x480 RGB and depth registered to RGB in mm.
/// Throws SourceError("... no Kinect v1 found ...") when none is plugged in.
class FreenectSource : public FrameSource {
 public:
  FreenectSource(int index, const SourceOptions& options);
  ~FreenectSource() override;
  bool next(RgbdFrame& frame) override;
  std::string name() const override { return "freenect:" + std::to_string(index_); }
  bool live() const override { return true; }

 private:
  int index_;
  SourceOptions options_;
  int64_t seq_ = 0;
};

/// Number of Kinect v1 devices libfreenect sees (0 when none or USB is unavailable).
int freenectDeviceCount();

// ---- files ------------------------------------------------------------------

/// A TUM-layout sequence folder (rgbd::SequenceFolder); capture times are the recorded ones.
class SequenceSource : public FrameSource {
 public:
  SequenceSource(const std::string& path, const SourceOptions& options);
  bool next(RgbdFrame& frame) override;
  std::string name() const override { return "tum:" + folder_.path(); }
  const SequenceFolder& folder() const { return folder_; }

 private:
  SequenceFolder folder_;
  SourceOptions options_;
  size_t index_ = 0;
  int64_t seq_ = 0, loop_offset_us_ = 0;
};

/// A list of frames loaded one at a time (PCD clouds, image pairs, the NYU frame).
class FileListSource : public FrameSource {
 public:
  enum class Kind { kPcd, kImagePair, kNyu };
  struct Item {
    std::string color, depth;  ///< depth empty for PCD
    int64_t utime = 0;         ///< 0 = spaced by options.rate_hz
  };
  FileListSource(Kind kind, std::vector<Item> items, const SourceOptions& options);
  bool next(RgbdFrame& frame) override;
  std::string name() const override;

 private:
  Kind kind_;
  std::vector<Item> items_;
  SourceOptions options_;
  size_t index_ = 0;
  int64_t seq_ = 0, base_utime_ = 0, loop_offset_us_ = 0;
};

/// Another file source read once into memory and replayed from there: a
/// benchmark's source that costs no file reading or image decoding per frame
/// (a live sensor delivers decoded images too). Holds at most `max_frames`
/// frames (~1.5 MB each at 640x480); with options.loop it replays them forever,
/// capture times continuing one frame period after the last. The frames are
/// read in the constructor (throws SourceError, e.g. when `inner` gives none).
class PreloadedSource : public FrameSource {
 public:
  PreloadedSource(std::unique_ptr<FrameSource> inner, size_t max_frames, bool loop);
  bool next(RgbdFrame& frame) override;
  std::string name() const override { return name_; }
  size_t size() const { return frames_.size(); }

 private:
  std::vector<RgbdFrame> frames_;
  std::string name_;
  bool loop_;
  size_t index_ = 0;
  int64_t seq_ = 0, loop_offset_us_ = 0, span_us_ = 0;
};


/// Colour image (8-bit, any of 1/3/4 channels) + 16-bit depth image.
RgbdFrame loadImagePair(const std::string& color, const std::string& depth, double depth_units_per_metre,
                        const CameraModel& camera);

/// NYU Depth v2 raw frame: the PGM holds little-endian raw disparity although
/// its header implies big-endian; metres = 351.3 / (1092.5 - raw).
RgbdFrame loadNyuFrame(const std::string& color_ppm, const std::string& depth_pgm, const CameraModel& camera);
/// The NYU disparity formula for one raw value, in mm (0 = no depth).
uint16_t nyuRawToMillimetres(uint16_t raw);

/// Pairs *_rgb.EXT with *_depth.EXT in `dir`, sorted; capture times parsed from
/// PCL grabber names (frame_20121214T142255.814212_rgb.tiff), else 0.
std::vector<FileListSource::Item> findImagePairs(const std::string& dir);
/// "pcd:" items: each path, a folder standing for its *.pcd files in name order.
/// Throws SourceError for a folder without any.
std::vector<FileListSource::Item> pcdItems(const std::vector<std::string>& paths);

}  // namespace rgbd::capture

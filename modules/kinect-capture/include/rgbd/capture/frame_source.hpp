#pragma once
// Where RGB-D frames come from: live sensors (OpenNI2 devices, a Kinect v1
// through libfreenect), recordings (.oni) and datasets on disk (TUM sequence
// folders, organized PCD clouds, colour+depth image pairs, the NYU raw frame).
// No LCM in here: the kinect-capture node and the rgbd-import tool share it.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rgbd/camera_model.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd::capture {

/// A source failed: a missing or unreadable file, an absent or lost device.
/// what() is one line naming the source and the reason.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  SourceError(const std::string& what, bool live) : std::runtime_error(what), live_(live) {}
  /// A live device that cannot be opened (absent, busy): worth retrying, as
  /// FrameSource::live() says of an open source; a file that fails is not.
  bool live() const { return live_; }

 private:
  bool live_ = false;
};

/// How to open a source. Every field has a default that works for the data at hand.
struct SourceOptions {
  std::string uri;            ///< see openSource()
  bool loop = false;          ///< file sources: start over at the end instead of ending
  bool realtime = true;       ///< .oni: play at the recorded speed (false: as fast as read, no frame lost)
  CameraModel camera;         ///< intrinsics used when the source does not carry its own
  bool camera_given = false;  ///< true: `camera` overrides what the source reports or estimates
  double depth_units_per_metre = 1000.0;  ///< image pairs: depth PNG/TIFF value per metre (TUM: 5000)
  double rate_hz = 30.0;      ///< sources without timestamps: frame spacing of their capture times
  int timeout_ms = 2000;      ///< live sources: no frame for this long = device lost
  /// Command-line intrinsics (addSourceOptions): fx <= 0 = not given; fy <= 0 = fx;
  /// cx, cy < 0 = the centre of the grid. finishSourceOptions() turns them into `camera`.
  struct GivenIntrinsics {
    double fx = 0, fy = 0, cx = -1, cy = -1;
  } given;
};

/// One stream of frames. Frames come with colour (RGB), depth (mm), intrinsics,
/// the capture time (utime, microseconds since the epoch) and `source`; `seq`
/// counts the frames of the source from 0 (the node renumbers what it publishes).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame; false at the end of a finite source. Throws SourceError
  /// when the source fails (a live device that stops delivering, a file that cannot be read).
  virtual bool next(RgbdFrame& frame) = 0;
  /// e.g. "openni2:Dummy", "tum:/data/seq1".
  virtual std::string name() const = 0;
  /// Live sensors (not files): losing one is retried rather than fatal.
  virtual bool live() const { return false; }
  /// Frames the source skipped so far (e.g. sensor frame-index gaps), not counting decimation.
  virtual int64_t skipped() const { return 0; }
};

/// Opens a source from its URI; throws SourceError with a one-line reason.
///   openni2:                  first OpenNI2 device (PrimeSense, Xtion, Carmine)
///   openni2:Dummy             OpenNI2 DummyDevice driver (any device URI after the colon)
///   oni:PATH, PATH.oni        an OpenNI2 recording
///   freenect:[INDEX]          Microsoft Kinect v1 through libfreenect (default 0)
///   tum:DIR, DIR (with rgb.txt)  a TUM-layout sequence folder
///   pcd:FILE[,FILE...], FILE.pcd  organized PointXYZRGBA clouds
///   pair:COLOR,DEPTH[;COLOR,DEPTH...]  colour + 16-bit depth images (depth_units_per_metre)
///   pairs:DIR                 every *_rgb.* / *_depth.* pair of a folder (PCL grabber TIFFs)
///   nyu:COLOR.ppm,DEPTH.pgm   the NYU Depth v2 raw frame (disparity converted to mm)
///   synthetic:NAME|suite[?seed=S&frames=N]  the project's generated scenes (rgbd-synth presets)
/// Other schemes can be added with registerSourceScheme().
std::unique_ptr<FrameSource> openSource(const SourceOptions& options);

/// The generated scenes of modules/synth (see the URI list above).
std::unique_ptr<FrameSource> makeSyntheticSource(const std::string& rest, const SourceOptions& options);

using SourceFactory = std::function<std::unique_ptr<FrameSource>(const std::string& rest, const SourceOptions&)>;
/// Adds a scheme ("synthetic" -> factory("..." after the colon, options)).
void registerSourceScheme(const std::string& scheme, SourceFactory factory);
/// The schemes openSource knows, for --help.
std::vector<std::string> sourceSchemes();

}  // namespace rgbd::capture

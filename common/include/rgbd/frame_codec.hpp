#pragma once
// An RGB-D frame as plain OpenCV images, and its encoding to and from the
// rgbd::frame_t message (colour raw or JPEG, depth raw or zlib).
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "rgbd/camera_model.hpp"

namespace rgbd {

class frame_t;

/// One RGB-D frame: colour CV_8UC3 in R,G,B order, depth CV_16UC1 in millimetres (0 = none),
/// both width x height.
struct RgbdFrame {
  cv::Mat color;
  cv::Mat depth;
  CameraModel camera;
  int64_t utime = 0;  ///< capture time, microseconds since the Unix epoch
  int64_t seq = 0;
  std::string source;
};

enum class ColorEncoding { kRaw, kJpeg };
enum class DepthEncoding { kRaw, kZlib, kZstd };

struct FrameEncoding {
  ColorEncoding color = ColorEncoding::kJpeg;
  int jpeg_quality = 90;  ///< 1..100
  DepthEncoding depth = DepthEncoding::kZstd;  ///< zstd 1: 2-3x faster than zlib 1 both ways, and smaller
  int zlib_level = 1;     ///< 0..9; 1 is fast and already halves Kinect depth
  int zstd_level = 1;     ///< 1..19
};

/// Encodes a frame; throws CodecError when the images do not fit the contract above.
frame_t encodeFrame(const RgbdFrame& frame, const FrameEncoding& encoding);

/// Decodes a validated frame message; throws CodecError naming what is wrong.
RgbdFrame decodeFrame(const frame_t& msg);

/// The same without the depth (left empty), for a consumer that reads colour only.
RgbdFrame decodeColour(const frame_t& msg);

/// Loads a 16-bit depth image in metres*scale and converts to millimetres (0 stays 0).
cv::Mat depthToMillimetres(const cv::Mat& depth16, double units_per_metre);

}  // namespace rgbd

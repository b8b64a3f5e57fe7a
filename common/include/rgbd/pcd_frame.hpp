#pragma once
// A PCD file as an RGB-D frame: the one reader of point-cloud files for every
// tool (capture's pcd: source, rgbd-segment, rgbd-segment-eval, the benches).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/camera_model.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd {

struct PcdReadOptions {
  /// Intrinsics of the cloud's grid; null = fitted to the organized cloud's points (estimateIntrinsics).
  const CameraModel* camera = nullptr;
  /// An unorganized cloud (height 1, e.g. mOSD's test43, whose NaNs were removed) is put back on a
  /// 640x480 grid by projecting each point with `camera` or, without one, the Kinect's nominal
  /// intrinsics (fx = fy = 525, centre 319.5, 239.5); the nearest point wins a pixel. Otherwise
  /// (the default) it is refused: a frame needs the sensor's pixel grid.
  bool reproject_unorganized = false;
};

/// The offline tools' reading of Kinect clouds (mOSD, PCL's test clouds): intrinsics fitted, an
/// unorganized cloud put back on the Kinect's grid.
inline constexpr PcdReadOptions kKinectPcd{nullptr, true};

/// PCD file -> frame: depth = z in mm (NaN or <= 0 -> 0, beyond 65.535 m -> 65535), colour from rgb/rgba
/// (grey without), intrinsics per `options`. When the file has a `label` field and `labels` is
/// given, *labels = that field on the frame grid (CV_16UC1); without the field *labels is left as
/// it was. Throws std::runtime_error naming the file and the reason (missing, a folder, not a
/// PCD, not organized, too few points to fit the intrinsics).
RgbdFrame loadPcdFrame(const std::string& path, const PcdReadOptions& options = {}, cv::Mat* labels = nullptr);

/// The .pcd files directly in folder `dir`, sorted by path (mOSD's layout); empty when there are none.
std::vector<std::string> pcdFilesIn(const std::string& dir);

/// Least-squares pinhole fit u = fx*x/z + cx, v = fy*y/z + cy over the valid points of an
/// organized cloud given as per-pixel x, y, z (CV_32FC3, metres, NaN = none). Throws
/// std::runtime_error when fewer than 100 points are valid or the fit is not a camera.
CameraModel estimateIntrinsics(const cv::Mat& xyz);

}  // namespace rgbd

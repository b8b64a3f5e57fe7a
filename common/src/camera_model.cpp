#include "rgbd/camera_model.hpp"

#include <string>

#include "rgbd/camera_intrinsics_t.hpp"

namespace rgbd {

CameraModel CameraModel::subsampled(int step) const {
  CameraModel m = *this;
  if (step <= 1) return m;
  // Grid pixel c covers full-grid pixel c*step, so u' = u / step exactly at sample points.
  m.fx = fx / step;
  m.fy = fy / step;
  m.cx = cx / step;
  m.cy = cy / step;
  m.width = (width + step - 1) / step;
  m.height = (height + step - 1) / step;
  return m;
}

std::string CameraModel::problem() const {
  if (!(std::isfinite(fx) && fx > 0.0) || !(std::isfinite(fy) && fy > 0.0))
    return "focal length must be positive (fx=" + std::to_string(fx) + ", fy=" + std::to_string(fy) + ")";
  if (!std::isfinite(cx) || !std::isfinite(cy)) return "principal point is not finite";
  if (width <= 0 || height <= 0)
    return "image size must be positive (" + std::to_string(width) + "x" + std::to_string(height) + ")";
  return "";
}

camera_intrinsics_t CameraModel::toMessage() const {
  camera_intrinsics_t msg;
  msg.fx = fx;
  msg.fy = fy;
  msg.cx = cx;
  msg.cy = cy;
  return msg;
}

CameraModel CameraModel::fromMessage(const camera_intrinsics_t& msg, int width, int height) {
  CameraModel m;
  m.fx = msg.fx;
  m.fy = msg.fy;
  m.cx = msg.cx;
  m.cy = msg.cy;
  m.width = width;
  m.height = height;
  return m;
}

}  // namespace rgbd

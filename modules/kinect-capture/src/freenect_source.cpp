#include <libfreenect.h>
#include <libfreenect_sync.h>

#include <chrono>
#include <cstring>

#include "rgbd/capture/sources.hpp"

namespace rgbd::capture {

int freenectDeviceCount() {
  freenect_context* ctx = nullptr;
  if (freenect_init(&ctx, nullptr) < 0 || ctx == nullptr) return 0;
  freenect_set_log_level(ctx, FREENECT_LOG_FATAL);
  const int n = freenect_num_devices(ctx);
  freenect_shutdown(ctx);
  return n < 0 ? 0 : n;
}

FreenectSource::FreenectSource(int index, const SourceOptions& options) : index_(index), options_(options) {
  // Asking the sync wrapper for a frame of an absent device would print and retry;
  // count the devices first for a clear one-line reason.
  const int n = freenectDeviceCount();
  if (n == 0) throw SourceError("freenect:" + std::to_string(index) + ": no Kinect v1 found (libfreenect sees no device)", true);
  if (index < 0 || index >= n)
    throw SourceError("freenect:" + std::to_string(index) + ": only " + std::to_string(n) + " Kinect v1 device(s) found",
                      true);
}

FreenectSource::~FreenectSource() { freenect_sync_stop(); }

bool FreenectSource::next(RgbdFrame& frame) {
  void* video = nullptr;
  void* depth = nullptr;
  uint32_t ts_video = 0, ts_depth = 0;
  // FREENECT_DEPTH_REGISTERED: millimetres, already on the 640x480 RGB grid.
  if (freenect_sync_get_depth(&depth, &ts_depth, index_, FREENECT_DEPTH_REGISTERED) != 0 ||
      freenect_sync_get_video(&video, &ts_video, index_, FREENECT_VIDEO_RGB) != 0)
    throw SourceError(name() + ": the Kinect v1 stopped delivering frames (unplugged?)");
  frame.color = cv::Mat(480, 640, CV_8UC3, video).clone();
  frame.depth = cv::Mat(480, 640, CV_16UC1, depth).clone();
  frame.camera = options_.camera;
  frame.camera.width = 640;
  frame.camera.height = 480;
  using namespace std::chrono;
  frame.utime = duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
  frame.seq = seq_++;
  frame.source = name();
  return true;
}

}  // namespace rgbd::capture

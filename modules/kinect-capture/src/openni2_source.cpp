#include <OpenNI.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <random>
#include <thread>

#include "rgbd/capture/sources.hpp"

namespace rgbd::capture {
namespace fs = std::filesystem;
namespace {

int64_t wallMicros() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

// OpenNI::initialize/shutdown are process-wide; sources come and go (retries).
std::mutex g_openni_mutex;
int g_openni_users = 0;

void acquireOpenNI() {
  std::lock_guard<std::mutex> lock(g_openni_mutex);
  if (g_openni_users == 0 && openni::OpenNI::initialize() != openni::STATUS_OK)
    throw SourceError(std::string("openni2: cannot initialise OpenNI2: ") + openni::OpenNI::getExtendedError());
  ++g_openni_users;
}

void releaseOpenNI() {
  std::lock_guard<std::mutex> lock(g_openni_mutex);
  if (--g_openni_users == 0) openni::OpenNI::shutdown();
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

// ---- the source -------------------------------------------------------------

struct OpenNI2Source::Impl {
  std::string uri;
  SourceOptions options;
  bool file = false;
  std::string temp_copy;  // patched copy of a recording without xnCropping
  bool acquired = false;
  openni::Device device;
  openni::VideoStream depth, color;
  bool depth_created = false, color_created = false, started = false;
  int64_t started_at_us = 0;
  openni::PlaybackControl* playback = nullptr;
  int recorded_frames = 0;
  bool registered = false, fov_intrinsics = false;
  CameraModel camera;
  openni::VideoFrameRef last_depth, last_color;  // the pair being converted
  std::deque<openni::VideoFrameRef> depth_q, color_q;
  static constexpr size_t kHeldBack = 8;
  int64_t last_unsynced_warning = 0;
  int last_depth_index = 0, last_color_index = 0;
  int64_t seq = 0, skipped = 0;
  // Device timestamps (microseconds since the stream started) -> epoch time.
  int64_t clock_offset = 0, wrap_offset = 0, last_ts = -1, last_utime = 0;
  int64_t period_us = 33333;

  ~Impl() { close(); }

  void close() {
    last_depth.release();
    last_color.release();
    depth_q.clear();
    color_q.clear();
    if (started) {
      // DummyDevice's stream threads sleep 33 ms per frame and only then look at
      // their (detached) run flag: destroying a stream, or unloading the driver
      // in OpenNI::shutdown, before they have left makes them run on freed memory
      // or unmapped code (the segfault at shutdown). Also the flag is first set by
      // the thread itself, so a stop within microseconds of start would be lost.
      const int64_t since_start = wallMicros() - started_at_us;
      if (since_start < 20000) std::this_thread::sleep_for(std::chrono::microseconds(20000 - since_start));
      depth.stop();
      color.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      started = false;
    }
    if (depth_created) depth.destroy();
    if (color_created) color.destroy();
    depth_created = color_created = false;
    if (device.isValid()) device.close();
    if (acquired) releaseOpenNI();
    acquired = false;
    if (!temp_copy.empty()) {
      std::error_code ec;
      fs::remove(temp_copy, ec);
      temp_copy.clear();
    }
  }

  std::string name() const { return file ? "oni:" + uri : "openni2:" + (uri.empty() ? std::string("any") : uri); }

  [[noreturn]] void fail(const std::string& what) {
    const std::string ext = oneLine(openni::OpenNI::getExtendedError());
    throw SourceError(name() + ": " + what + (ext.empty() ? "" : " (" + ext + ")"), /*live=*/!file);
  }

  void pickMode(openni::VideoStream& s, openni::PixelFormat want) {
    const openni::SensorInfo& info = s.getSensorInfo();
    const auto& modes = info.getSupportedVideoModes();
    int best = -1;
    for (int i = 0; i < modes.getSize(); ++i) {
      if (modes[i].getPixelFormat() != want) continue;
      const bool vga = modes[i].getResolutionX() == 640 && modes[i].getResolutionY() == 480;
      if (best < 0 || (vga && modes[i].getFps() == 30)) best = i;
    }
    if (best >= 0) s.setVideoMode(modes[best]);  // failure leaves the current mode, checked below
  }

  // Opens the device or recording, creates, checks and starts both streams;
  // on a throw, close() (in ~Impl) undoes what was done.
  void open() {
    file = endsWith(uri, ".oni") || (fs::is_regular_file(uri));
    openDevice(file ? playableRecording() : uri);
    createStreams();
    if (file)
      readRecordingSetup();
    else
      configureLiveStreams();
    checkPixelFormats();
    setIntrinsics(color.getVideoMode());
    if (depth.start() != openni::STATUS_OK) fail("cannot start the depth stream");
    started = true;
    started_at_us = wallMicros();
    if (color.start() != openni::STATUS_OK) fail("cannot start the colour stream");
  }

  // The recording to play: uri itself, or a patched copy when it lacks
  // xnCropping (see addOniCropping: without it OpenNI 2.2 plays no frame at all).
  std::string playableRecording() {
    if (!fs::is_regular_file(uri)) throw SourceError("oni:" + uri + ": no such file");
    if (oniHasCropping(uri)) return uri;
    std::random_device rd;
    temp_copy = (fs::temp_directory_path() / ("rgbd-oni-" + std::to_string(rd()) + ".oni")).string();
    fs::copy_file(uri, temp_copy, fs::copy_options::overwrite_existing);
    addOniCropping(temp_copy);
    spdlog::info("{}: recording lacks xnCropping (OpenNI 2.2 would play no frame); playing a patched copy", name());
    return temp_copy;
  }

  // OpenNI2 up, the device (or recording) at open_uri opened and, for a
  // recording, its playback set up (loop, pace).
  void openDevice(const std::string& open_uri) {
    try {
      acquireOpenNI();
    } catch (const SourceError& e) {
      throw SourceError(e.what(), /*live=*/!file);
    }
    acquired = true;
    const char* u = open_uri.empty() ? openni::ANY_DEVICE : open_uri.c_str();
    if (device.open(u) != openni::STATUS_OK) {
      if (!file && uri.empty()) fail("no OpenNI2 device found (PrimeSense/Xtion; a Kinect v1 needs freenect:)");
      fail(file ? "cannot open the recording" : "cannot open device '" + uri + "'");
    }
    if (!file) return;
    playback = device.getPlaybackControl();
    if (playback == nullptr) fail("the recording has no playback control");
    playback->setRepeatEnabled(options.loop);
    // Manual speed (-1): the player hands out the next frame only when asked,
    // so reading as fast as we can loses nothing; speed 1 keeps the recorded pace.
    playback->setSpeed(options.realtime ? 1.0f : -1.0f);
  }

  void createStreams() {
    if (!device.hasSensor(openni::SENSOR_DEPTH)) fail("has no depth sensor");
    if (!device.hasSensor(openni::SENSOR_COLOR)) fail("has no colour sensor");
    if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK) fail("cannot create the depth stream");
    depth_created = true;
    if (color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK) fail("cannot create the colour stream");
    color_created = true;
  }

  // A live device: VGA at 30 Hz if offered, not mirrored, depth registered to
  // colour where the driver can.
  void configureLiveStreams() {
    pickMode(depth, openni::PIXEL_FORMAT_DEPTH_1_MM);
    pickMode(color, openni::PIXEL_FORMAT_RGB888);
    depth.setMirroringEnabled(false);
    color.setMirroringEnabled(false);
    if (device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
      registered = device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) == openni::STATUS_OK;
    device.setDepthColorSyncEnabled(true);  // not every driver has it (Dummy does not); pairing below copes
    if (!registered) spdlog::warn("{}: depth-to-colour registration not supported; depth is not registered", name());
  }

  void readRecordingSetup() {
    registered = device.getImageRegistrationMode() == openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR;
    recorded_frames = std::min(playback->getNumberOfFrames(depth), playback->getNumberOfFrames(color));
  }

  void checkPixelFormats() {
    const openni::PixelFormat df = depth.getVideoMode().getPixelFormat();
    if (df != openni::PIXEL_FORMAT_DEPTH_1_MM && df != openni::PIXEL_FORMAT_DEPTH_100_UM)
      fail("depth stream is not in millimetres or 100 um (format " + std::to_string(df) + ")");
    if (color.getVideoMode().getPixelFormat() != openni::PIXEL_FORMAT_RGB888)
      fail("colour stream is not RGB888 (format " + std::to_string(color.getVideoMode().getPixelFormat()) + ")");
  }

  // The frame period and the colour camera's intrinsics: from its field of view
  // unless configured (or the driver reports none).
  void setIntrinsics(const openni::VideoMode& cm) {
    if (cm.getFps() > 0) period_us = 1000000 / cm.getFps();
    camera.width = cm.getResolutionX();
    camera.height = cm.getResolutionY();
    const float hfov = color.getHorizontalFieldOfView(), vfov = color.getVerticalFieldOfView();
    if (!options.camera_given && hfov > 0.1f && vfov > 0.1f) {
      camera.fx = camera.width / 2.0 / std::tan(hfov / 2.0);
      camera.fy = camera.height / 2.0 / std::tan(vfov / 2.0);
      camera.cx = (camera.width - 1) / 2.0;
      camera.cy = (camera.height - 1) / 2.0;
      fov_intrinsics = true;
    } else {
      // Configured intrinsics are for their own grid; scale them to this one.
      const double sx = options.camera.width > 0 ? double(camera.width) / options.camera.width : 1.0;
      const double sy = options.camera.height > 0 ? double(camera.height) / options.camera.height : 1.0;
      camera.fx = options.camera.fx * sx;
      camera.fy = options.camera.fy * sy;
      camera.cx = (options.camera.cx + 0.5) * sx - 0.5;
      camera.cy = (options.camera.cy + 0.5) * sy - 0.5;
    }
  }

  // Depth and colour frames of one instant: the same frame index in a recording
  // (the Recorder numbers each stream from 1); live, timestamps within half a period.
  bool samePair(const openni::VideoFrameRef& d, const openni::VideoFrameRef& c) const {
    if (file) return d.getFrameIndex() == c.getFrameIndex();
    const int64_t dt = static_cast<int64_t>(d.getTimestamp()) - static_cast<int64_t>(c.getTimestamp());
    return std::llabs(dt) <= period_us / 2;
  }

  bool atEnd() const {
    return file && !options.loop && recorded_frames > 0 && last_depth_index >= recorded_frames &&
           last_color_index >= recorded_frames;
  }

  // Finds the oldest depth/colour pair among the frames held back; frames older
  // than it will never find a partner and count as skipped.
  bool takePair() {
    for (size_t i = 0; i < depth_q.size(); ++i) {
      for (size_t j = 0; j < color_q.size(); ++j) {
        if (!samePair(depth_q[i], color_q[j])) continue;
        skipped += static_cast<int64_t>(i + j);
        last_depth = depth_q[i];
        last_color = color_q[j];
        depth_q.erase(depth_q.begin(), depth_q.begin() + static_cast<long>(i) + 1);
        color_q.erase(color_q.begin(), color_q.begin() + static_cast<long>(j) + 1);
        return true;
      }
    }
    return false;
  }

  bool next(RgbdFrame& out) {
    openni::VideoStream* streams[2] = {&depth, &color};
    while (true) {
      if (atEnd() && !takePair()) return false;
      if (last_depth.isValid()) break;  // atEnd found one
      int ready = -1;
      // Recordings played manually answer at once; a quiet recording has ended.
      const int timeout = file ? std::min(options.timeout_ms, options.realtime ? 2000 : 500) : options.timeout_ms;
      const openni::Status st = openni::OpenNI::waitForAnyStream(streams, 2, &ready, timeout);
      if (st != openni::STATUS_OK) {
        if (file && (atEnd() || !options.loop)) return false;
        throw SourceError(name() + ": no frame for " + std::to_string(timeout) + " ms (device unplugged or stopped?)");
      }
      openni::VideoFrameRef f;
      if (streams[ready]->readFrame(&f) != openni::STATUS_OK) fail("readFrame failed");
      auto& q = ready == 0 ? depth_q : color_q;
      (ready == 0 ? last_depth_index : last_color_index) = f.getFrameIndex();
      q.push_back(f);
      if (takePair()) break;
      // Drivers deliver a stream's frames up to a period apart from its partner's:
      // a few held back are enough. More means the two streams' clocks have drifted
      // apart (DummyDevice numbers each stream on its own, and a loaded machine
      // delays one thread more than the other): pair the newest frames by arrival.
      if (q.size() > kHeldBack && !depth_q.empty() && !color_q.empty()) {
        skipped += static_cast<int64_t>(depth_q.size() + color_q.size()) - 2;
        last_depth = depth_q.back();
        last_color = color_q.back();
        depth_q.clear();
        color_q.clear();
        const int64_t now = wallMicros();
        if (now - last_unsynced_warning > 5000000) {
          spdlog::warn("{}: depth and colour timestamps {} ms apart; pairing the newest frames by arrival", name(),
                       (static_cast<int64_t>(last_depth.getTimestamp()) - static_cast<int64_t>(last_color.getTimestamp())) / 1000);
          last_unsynced_warning = now;
        }
        break;
      }
      if (q.size() > kHeldBack) {  // the partner stream delivers nothing at all
        q.pop_front();
        ++skipped;
      }
    }
    convert(out);
    last_depth.release();
    last_color.release();
    return true;
  }

  void convert(RgbdFrame& out) {
    const openni::VideoFrameRef& c = last_color;
    const openni::VideoFrameRef& d = last_depth;
    cv::Mat rgb(c.getHeight(), c.getWidth(), CV_8UC3, const_cast<void*>(c.getData()), c.getStrideInBytes());
    out.color = rgb.clone();
    cv::Mat raw(d.getHeight(), d.getWidth(), CV_16UC1, const_cast<void*>(d.getData()), d.getStrideInBytes());
    cv::Mat mm = raw.clone();
    if (d.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_DEPTH_100_UM) mm.convertTo(mm, CV_16U, 0.1);
    if (mm.size() != out.color.size()) cv::resize(mm, mm, out.color.size(), 0, 0, cv::INTER_NEAREST);
    out.depth = mm;
    out.camera = camera;
    out.camera.width = out.color.cols;
    out.camera.height = out.color.rows;
    // Device time (us since the stream started, restarting with each loop of a recording) -> epoch.
    int64_t ts = static_cast<int64_t>(c.getTimestamp());
    if (last_ts >= 0 && ts + wrap_offset < last_ts) wrap_offset = last_ts + period_us - ts;
    ts += wrap_offset;
    const int64_t now = wallMicros();
    if (last_ts < 0) clock_offset = now - ts;
    last_ts = ts;
    int64_t utime = clock_offset + ts;
    // A live device's clock drifts from ours (DummyDevice's by 1%): re-anchor when
    // the estimate lies in the future or more than 10 ms behind the frame's arrival.
    // Recordings keep their recorded spacing.
    if (!file && (utime > now || now - utime > 10000)) {
      clock_offset = now - ts;
      utime = now;
    }
    if (utime <= last_utime) utime = last_utime + 1;
    last_utime = utime;
    out.utime = utime;
    out.seq = seq++;
    out.source = name();
  }
};

OpenNI2Source::OpenNI2Source(const std::string& uri, const SourceOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->uri = uri;
  impl_->options = options;
  impl_->open();  // on a throw, ~Impl closes what was opened
}

OpenNI2Source::~OpenNI2Source() = default;
bool OpenNI2Source::next(RgbdFrame& frame) { return impl_->next(frame); }
std::string OpenNI2Source::name() const { return impl_->name(); }
bool OpenNI2Source::live() const { return !impl_->file; }
int64_t OpenNI2Source::skipped() const { return impl_->skipped; }
bool OpenNI2Source::intrinsicsFromDevice() const { return impl_->fov_intrinsics; }
int OpenNI2Source::recordedFrames() const { return impl_->recorded_frames; }

void recordOpenNI2(const std::string& uri, const std::string& path, int frames, bool make_playable) {
  if (frames <= 0) throw SourceError("record: the number of frames must be positive");
  acquireOpenNI();
  struct Release {
    ~Release() { releaseOpenNI(); }
  } release;
  openni::Device device;
  if (device.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK)
    throw SourceError("record: cannot open '" + uri + "' (" + oneLine(openni::OpenNI::getExtendedError()) + ")");
  openni::VideoStream depth, color;
  if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK ||
      color.create(device, openni::SENSOR_COLOR) != openni::STATUS_OK)
    throw SourceError("record: cannot create the streams of '" + uri + "'");
  depth.start();
  color.start();
  const int64_t started = wallMicros();
  std::string error;
  openni::Recorder recorder;
  if (recorder.create(path.c_str()) != openni::STATUS_OK) {
    error = "record: cannot create '" + path + "'";
  } else if (recorder.attach(depth, false) != openni::STATUS_OK || recorder.attach(color, false) != openni::STATUS_OK) {
    error = "record: cannot attach the streams";
  } else {
    recorder.start();
    // start() only queues a message to the Recorder's thread, which records
    // frames from when it has handled it: give it time, then count with a margin
    // of one frame, so that at least `frames` pairs are in the file.
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    openni::VideoStream* streams[2] = {&depth, &color};
    int depth_frames = 0;
    openni::VideoFrameRef f;
    while (depth_frames < frames + 1) {
      int ready = -1;
      if (openni::OpenNI::waitForAnyStream(streams, 2, &ready, 2000) != openni::STATUS_OK) {
        error = "record: no frame from '" + uri + "' for 2 s";
        break;
      }
      streams[ready]->readFrame(&f);
      if (ready == 0) ++depth_frames;
    }
    // One more colour frame so that the last depth frame has its partner.
    int ready = -1;
    if (error.empty() && openni::OpenNI::waitForAnyStream(&streams[1], 1, &ready, 2000) == openni::STATUS_OK)
      color.readFrame(&f);
    recorder.stop();
  }
  // See Impl::close: stop, let the driver threads leave, then destroy.
  const int64_t since = wallMicros() - started;
  if (since < 20000) std::this_thread::sleep_for(std::chrono::microseconds(20000 - since));
  depth.stop();
  color.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  // The recorder goes only after the streams have stopped: Recorder::destroy locks its
  // stream table and then each stream's recorder list, while a stream delivering a frame
  // holds its list and waits for the table (a lock-order deadlock in OpenNI 2.2, seen
  // about once in 30 runs when the streams still ran).
  recorder.destroy();  // writes the seek tables and the end record
  depth.destroy();
  color.destroy();
  device.close();
  if (!error.empty()) throw SourceError(error);
  if (make_playable) addOniCropping(path);
}

}  // namespace rgbd::capture

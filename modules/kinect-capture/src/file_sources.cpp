#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "rgbd/capture/sources.hpp"
#include "rgbd/pcd_frame.hpp"

namespace rgbd::capture {
namespace fs = std::filesystem;
namespace {

std::string sizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

int64_t wallMicros() {
  using namespace std::chrono;
  return duration_cast<microseconds>(system_clock::now().time_since_epoch()).count();
}

cv::Mat readImage(const std::string& path, int flags, const char* what) {
  if (!fs::exists(path)) throw SourceError(std::string(what) + " image '" + path + "' does not exist");
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw SourceError(std::string(what) + " image '" + path + "' cannot be read: " + e.err);
  }
  if (m.empty()) throw SourceError(std::string(what) + " image '" + path + "' cannot be read (not an image?)");
  return m;
}

cv::Mat toRgb8(const cv::Mat& in, const std::string& path) {
  cv::Mat m = in;
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 257.0);
  if (m.depth() != CV_8U) throw SourceError("colour image '" + path + "' is not 8- or 16-bit");
  cv::Mat rgb;
  switch (m.channels()) {
    case 1: cv::cvtColor(m, rgb, cv::COLOR_GRAY2RGB); break;
    case 3: cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB); break;  // imread gives BGR
    case 4: cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGB); break;
    default: throw SourceError("colour image '" + path + "' has " + std::to_string(m.channels()) + " channels");
  }
  return rgb;
}

CameraModel sized(CameraModel camera, const cv::Mat& image) {
  camera.width = image.cols;
  camera.height = image.rows;
  return camera;
}

}  // namespace

// ---- TUM folder -------------------------------------------------------------

SequenceSource::SequenceSource(const std::string& path, const SourceOptions& options)
    : folder_([&] {
        try {
          return SequenceFolder::open(path);
        } catch (const std::exception& e) {
          throw SourceError(std::string("tum:") + path + ": " + e.what());
        }
      }()),
      options_(options) {
  if (folder_.size() == 0) throw SourceError("tum:" + path + ": the sequence has no frame with colour and depth");
}

bool SequenceSource::next(RgbdFrame& frame) {
  if (index_ >= folder_.size()) {
    if (!options_.loop) return false;
    // The next pass continues the clock one frame period after the last frame.
    const double span = folder_.timestamp(folder_.size() - 1) - folder_.timestamp(0);
    const double period = folder_.size() > 1 ? span / (folder_.size() - 1) : 1.0 / options_.rate_hz;
    loop_offset_us_ += static_cast<int64_t>(std::llround((span + period) * 1e6));
    index_ = 0;
  }
  try {
    frame = folder_.load(index_);
  } catch (const std::exception& e) {
    throw SourceError(name() + ": " + e.what());
  }
  if (options_.camera_given) frame.camera = sized(options_.camera, frame.color);
  frame.utime = static_cast<int64_t>(std::llround(folder_.timestamp(index_) * 1e6)) + loop_offset_us_;
  frame.seq = seq_++;
  frame.source = name();
  ++index_;
  return true;
}

// ---- preloaded ---------------------------------------------------------------

PreloadedSource::PreloadedSource(std::unique_ptr<FrameSource> inner, size_t max_frames, bool loop)
    : name_(inner->name()), loop_(loop) {
  if (inner->live()) throw SourceError(name_ + ": a live source cannot be preloaded");
  RgbdFrame f;
  while (frames_.size() < max_frames && inner->next(f)) {
    // The next pass must not start before the first, whatever the inner source's looping.
    if (!frames_.empty() && f.utime <= frames_.back().utime) break;
    frames_.push_back(f);
    f = RgbdFrame();  // the cv::Mats are shared: a fresh frame for the next read
  }
  if (frames_.empty()) throw SourceError(name_ + ": no frame to preload");
  const int64_t span = frames_.back().utime - frames_.front().utime;
  const int64_t period = frames_.size() > 1 ? span / static_cast<int64_t>(frames_.size() - 1) : 33333;
  span_us_ = span + period;
}

bool PreloadedSource::next(RgbdFrame& frame) {
  if (index_ >= frames_.size()) {
    if (!loop_) return false;
    index_ = 0;
    loop_offset_us_ += span_us_;
  }
  const RgbdFrame& f = frames_[index_++];
  frame = f;  // shares the pixels: the caller only reads them (encodeFrame)
  frame.utime = f.utime + loop_offset_us_;
  frame.seq = seq_++;
  return true;
}

// ---- PCD, image pairs, NYU ----------------------------------------------------

FileListSource::FileListSource(Kind kind, std::vector<Item> items, const SourceOptions& options)
    : kind_(kind), items_(std::move(items)), options_(options), base_utime_(wallMicros()) {
  if (items_.empty()) throw SourceError(name() + ": no files given");
  if (!(options_.rate_hz > 0)) throw SourceError(name() + ": rate must be positive");
  for (const Item& it : items_) {
    if (!fs::exists(it.color)) throw SourceError(name() + ": '" + it.color + "' does not exist");
    if (!it.depth.empty() && !fs::exists(it.depth)) throw SourceError(name() + ": '" + it.depth + "' does not exist");
  }
}

std::string FileListSource::name() const {
  const char* scheme = kind_ == Kind::kPcd ? "pcd:" : kind_ == Kind::kNyu ? "nyu:" : "pair:";
  return scheme + (items_.empty() ? std::string() : items_.front().color);
}

bool FileListSource::next(RgbdFrame& frame) {
  const int64_t period_us = static_cast<int64_t>(std::llround(1e6 / options_.rate_hz));
  if (index_ >= items_.size()) {
    if (!options_.loop) return false;
    const bool stamped = items_.front().utime != 0;
    const int64_t span = stamped ? items_.back().utime - items_.front().utime
                                 : static_cast<int64_t>(items_.size() - 1) * period_us;
    loop_offset_us_ += span + period_us;
    index_ = 0;
  }
  const Item& it = items_[index_];
  const CameraModel* given = options_.camera_given ? &options_.camera : nullptr;
  switch (kind_) {
    case Kind::kPcd:
      try {
        frame = rgbd::loadPcdFrame(it.color, {given});
      } catch (const std::runtime_error& e) {
        throw SourceError(e.what());
      }
      break;
    case Kind::kImagePair: frame = loadImagePair(it.color, it.depth, options_.depth_units_per_metre, options_.camera); break;
    case Kind::kNyu: frame = loadNyuFrame(it.color, it.depth, options_.camera); break;
  }
  frame.utime = (it.utime != 0 ? it.utime : base_utime_ + static_cast<int64_t>(index_) * period_us) + loop_offset_us_;
  frame.seq = seq_++;
  frame.source = name();
  ++index_;
  return true;
}

RgbdFrame loadImagePair(const std::string& color, const std::string& depth, double depth_units_per_metre,
                        const CameraModel& camera) {
  RgbdFrame frame;
  frame.color = toRgb8(readImage(color, cv::IMREAD_UNCHANGED, "colour"), color);
  const cv::Mat d = readImage(depth, cv::IMREAD_ANYDEPTH, "depth");
  if (d.type() != CV_16UC1) throw SourceError("depth image '" + depth + "' is not 16-bit single-channel");
  if (d.size() != frame.color.size())
    throw SourceError("depth image '" + depth + "' is " + sizeText(d) + " but colour image '" + color + "' is " +
                      sizeText(frame.color));
  if (!(depth_units_per_metre > 0)) throw SourceError("depth units per metre must be positive");
  frame.depth = std::abs(depth_units_per_metre - 1000.0) < 1e-9 ? d : depthToMillimetres(d, depth_units_per_metre);
  frame.camera = sized(camera, frame.color);
  return frame;
}

uint16_t nyuRawToMillimetres(uint16_t raw) {
  // 2047 is the Kinect's "no reading"; beyond ~1084 the formula leaves the sensor's range (> 40 m).
  if (raw >= 1084) return 0;
  const double metres = 351.3 / (1092.5 - raw);
  if (!(metres > 0.0) || metres > 20.0) return 0;
  return static_cast<uint16_t>(std::lround(metres * 1000.0));
}

RgbdFrame loadNyuFrame(const std::string& color_ppm, const std::string& depth_pgm, const CameraModel& camera) {
  RgbdFrame frame;
  frame.color = toRgb8(readImage(color_ppm, cv::IMREAD_UNCHANGED, "colour"), color_ppm);
  // OpenCV honours the PGM's big-endian byte order; the file is little-endian, so swap back.
  const cv::Mat d = readImage(depth_pgm, cv::IMREAD_ANYDEPTH, "depth");
  if (d.type() != CV_16UC1) throw SourceError("NYU depth '" + depth_pgm + "' is not a 16-bit PGM");
  if (d.size() != frame.color.size())
    throw SourceError("depth image '" + depth_pgm + "' is " + sizeText(d) + " but colour image '" + color_ppm +
                      "' is " + sizeText(frame.color));
  frame.depth.create(d.size(), CV_16UC1);
  for (int v = 0; v < d.rows; ++v) {
    const uint16_t* in = d.ptr<uint16_t>(v);
    uint16_t* out = frame.depth.ptr<uint16_t>(v);
    for (int u = 0; u < d.cols; ++u) out[u] = nyuRawToMillimetres(static_cast<uint16_t>((in[u] >> 8) | (in[u] << 8)));
  }
  frame.camera = sized(camera, frame.color);
  return frame;
}

std::vector<FileListSource::Item> pcdItems(const std::vector<std::string>& paths) {
  std::vector<FileListSource::Item> items;
  for (const std::string& path : paths) {
    if (!fs::is_directory(path)) {
      items.push_back({path, "", 0});
      continue;
    }
    const std::vector<std::string> files = pcdFilesIn(path);
    if (files.empty()) throw SourceError("pcd:" + path + ": the folder has no .pcd file");
    for (const std::string& f : files) items.push_back({f, "", 0});
  }
  return items;
}

std::vector<FileListSource::Item> findImagePairs(const std::string& dir) {
  if (!fs::is_directory(dir)) throw SourceError("pairs:" + dir + ": no such folder");
  std::map<std::string, FileListSource::Item> by_stem;
  static const std::regex kName(R"((.*)_(rgb|depth)\.[A-Za-z0-9]+)");
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (!std::regex_match(file, m, kName)) continue;
    auto& item = by_stem[m[1].str()];
    (m[2] == "rgb" ? item.color : item.depth) = entry.path().string();
  }
  std::vector<FileListSource::Item> items;
  static const std::regex kStamp(R"(.*(\d{8})T(\d{6})\.(\d{6}))");
  for (auto& [stem, item] : by_stem) {
    if (item.color.empty() || item.depth.empty())
      throw SourceError("pairs:" + dir + ": '" + stem + "' has " + (item.color.empty() ? "no colour" : "no depth") +
                        " image");
    std::smatch m;
    if (std::regex_match(stem, m, kStamp)) {
      std::tm tm{};
      const std::string d = m[1], t = m[2];
      tm.tm_year = std::stoi(d.substr(0, 4)) - 1900;
      tm.tm_mon = std::stoi(d.substr(4, 2)) - 1;
      tm.tm_mday = std::stoi(d.substr(6, 2));
      tm.tm_hour = std::stoi(t.substr(0, 2));
      tm.tm_min = std::stoi(t.substr(2, 2));
      tm.tm_sec = std::stoi(t.substr(4, 2));
      item.utime = static_cast<int64_t>(timegm(&tm)) * 1000000 + std::stoll(m[3]);
    }
    items.push_back(item);
  }
  if (items.empty()) throw SourceError("pairs:" + dir + ": no *_rgb.* / *_depth.* image pairs");
  return items;
}

}  // namespace rgbd::capture

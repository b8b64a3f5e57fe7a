#include "rgbd/sequence_folder.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace rgbd {
namespace {

struct ListEntry {
  double timestamp;
  std::string file;
};

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

std::vector<ListEntry> readList(const fs::path& folder, const std::string& list_name) {
  const fs::path list = folder / list_name;
  std::ifstream in(list);
  if (!in) fail(list.string() + ": cannot be read");
  std::vector<ListEntry> entries;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    ListEntry e;
    if (!(fields >> e.timestamp >> e.file))
      fail(list.string() + " line " + std::to_string(line_no) + ": expected 'timestamp filename', got '" + line + "'");
    if (!fs::exists(folder / e.file))
      fail(list.string() + " line " + std::to_string(line_no) + ": " + (folder / e.file).string() + " does not exist");
    entries.push_back(e);
  }
  std::sort(entries.begin(), entries.end(), [](const ListEntry& a, const ListEntry& b) { return a.timestamp < b.timestamp; });
  return entries;
}

CameraModel readCamera(const fs::path& file, double& depth_scale) {
  if (!fs::exists(file)) fail(file.string() + ": missing (fx, fy, cx, cy, width, height, depth_scale)");
  YAML::Node y;
  try {
    y = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    fail(file.string() + ": not valid YAML: " + e.what());
  }
  CameraModel c;
  try {
    for (const char* key : {"fx", "fy", "cx", "cy", "width", "height"})
      if (!y[key]) fail(file.string() + ": key '" + key + "' is missing");
    c.fx = y["fx"].as<double>();
    c.fy = y["fy"].as<double>();
    c.cx = y["cx"].as<double>();
    c.cy = y["cy"].as<double>();
    c.width = y["width"].as<int>();
    c.height = y["height"].as<int>();
    depth_scale = y["depth_scale"] ? y["depth_scale"].as<double>() : 5000.0;
  } catch (const YAML::Exception& e) {
    fail(file.string() + ": a value is not a number: " + e.what());
  }
  if (const std::string p = c.problem(); !p.empty()) fail(file.string() + ": " + p);
  if (!(depth_scale > 0)) fail(file.string() + ": depth_scale must be positive");
  return c;
}

}  // namespace

std::string timestampName(double seconds) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", seconds);
  return buf;
}

SequenceFolder SequenceFolder::open(const std::string& path, double max_dt) {
  const fs::path folder(path);
  if (!fs::is_directory(folder)) fail(path + ": not a folder");
  SequenceFolder seq;
  seq.path_ = path;
  seq.camera_ = readCamera(folder / "camera.yaml", seq.depth_scale_);
  const std::vector<ListEntry> rgb = readList(folder, "rgb.txt");
  const std::vector<ListEntry> depth = readList(folder, "depth.txt");
  for (const ListEntry& c : rgb) {
    // Nearest depth frame in time (both lists sorted).
    auto it = std::lower_bound(depth.begin(), depth.end(), c.timestamp,
                               [](const ListEntry& e, double t) { return e.timestamp < t; });
    const ListEntry* best = nullptr;
    if (it != depth.end()) best = &*it;
    if (it != depth.begin() && (!best || std::fabs(std::prev(it)->timestamp - c.timestamp) < std::fabs(best->timestamp - c.timestamp)))
      best = &*std::prev(it);
    if (!best || std::fabs(best->timestamp - c.timestamp) > max_dt) {
      ++seq.unmatched_;
      continue;
    }
    seq.frames_.push_back({c.timestamp, (folder / c.file).string(), (folder / best->file).string(), {}});
  }
  const fs::path labels = folder / "labels.csv";
  if (fs::exists(labels)) {
    seq.has_labels_ = true;
    std::ifstream in(labels);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '#' || line.rfind("timestamp", 0) == 0) continue;
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream fields(line);
      double t;
      int x0, y0, x1, y1;
      std::string label;
      if (!(fields >> t >> x0 >> y0 >> x1 >> y1))
        fail(labels.string() + " line " + std::to_string(line_no) + ": expected timestamp,x_min,y_min,x_max,y_max,label");
      fields >> label;
      if (x1 < x0 || y1 < y0)
        fail(labels.string() + " line " + std::to_string(line_no) + ": box has x_max < x_min or y_max < y_min");
      // A label belongs to the frame of the same timestamp (to the microsecond).
      auto it = std::find_if(seq.frames_.begin(), seq.frames_.end(),
                             [t](const Entry& e) { return std::fabs(e.timestamp - t) < 5e-7; });
      if (it == seq.frames_.end())
        fail(labels.string() + " line " + std::to_string(line_no) + ": no frame has timestamp " + timestampName(t));
      it->labels.push_back({cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1), label});
    }
  }
  return seq;
}

std::string SequenceFolder::name() const {
  fs::path p(path_);
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

std::string SequenceFolder::frameName(size_t i) const { return fs::path(frames_.at(i).rgb).stem().string(); }

RgbdFrame SequenceFolder::load(size_t i) const {
  const Entry& e = frames_.at(i);
  cv::Mat bgr = cv::imread(e.rgb, cv::IMREAD_COLOR);
  if (bgr.empty()) fail(e.rgb + ": not a readable image");
  cv::Mat depth = cv::imread(e.depth, cv::IMREAD_UNCHANGED);
  if (depth.empty()) fail(e.depth + ": not a readable image");
  if (depth.type() != CV_16UC1) fail(e.depth + ": depth must be a 16-bit single-channel image");
  if (depth.size() != bgr.size())
    fail(e.depth + ": depth is " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) + " but colour is " +
         std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
  if (bgr.cols != camera_.width || bgr.rows != camera_.height)
    fail(e.rgb + ": image is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " but camera.yaml says " +
         std::to_string(camera_.width) + "x" + std::to_string(camera_.height));
  RgbdFrame f;
  cv::cvtColor(bgr, f.color, cv::COLOR_BGR2RGB);
  f.depth = depthToMillimetres(depth, depth_scale_);
  f.camera = camera_;
  f.utime = static_cast<int64_t>(std::llround(e.timestamp * 1e6));
  f.seq = static_cast<int64_t>(i);
  f.source = "tum:" + path_;
  return f;
}

SequenceWriter::SequenceWriter(const std::string& path, const CameraModel& camera, double depth_scale)
    : path_(path), camera_(camera), depth_scale_(depth_scale) {
  std::error_code ec;
  fs::create_directories(fs::path(path) / "rgb", ec);
  fs::create_directories(fs::path(path) / "depth", ec);
  if (ec || !fs::is_directory(fs::path(path) / "depth")) fail(path + ": cannot create the sequence folder");
  if (!(depth_scale > 0)) fail("depth_scale must be positive");
  rgb_list_ = "# color images\n# timestamp filename\n";
  depth_list_ = "# depth images (16-bit, metres = value / depth_scale)\n# timestamp filename\n";
  label_rows_ = "timestamp,x_min,y_min,x_max,y_max,label\n";
}

SequenceWriter::~SequenceWriter() {
  try {
    close();
  } catch (...) {
  }
}

void SequenceWriter::write(const RgbdFrame& frame, double timestamp, const std::vector<BoxLabel>& labels) {
  if (closed_) fail(path_ + ": sequence already closed");
  const std::string name = timestampName(timestamp);
  cv::Mat bgr, depth;
  cv::cvtColor(frame.color, bgr, cv::COLOR_RGB2BGR);
  frame.depth.convertTo(depth, CV_16UC1, depth_scale_ / 1000.0);  // mm -> units; 0 stays 0
  const std::string rgb_file = "rgb/" + name + ".png", depth_file = "depth/" + name + ".png";
  if (!cv::imwrite((fs::path(path_) / rgb_file).string(), bgr) ||
      !cv::imwrite((fs::path(path_) / depth_file).string(), depth))
    fail(path_ + ": cannot write frame " + name);
  rgb_list_ += name + " " + rgb_file + "\n";
  depth_list_ += name + " " + depth_file + "\n";
  for (const BoxLabel& l : labels)
    label_rows_ += name + "," + std::to_string(l.box.x) + "," + std::to_string(l.box.y) + "," +
                   std::to_string(l.box.x + l.box.width - 1) + "," + std::to_string(l.box.y + l.box.height - 1) + "," +
                   l.label + "\n";
}

void SequenceWriter::close() {
  if (closed_) return;
  closed_ = true;
  const fs::path p(path_);
  std::ofstream(p / "rgb.txt") << rgb_list_;
  std::ofstream(p / "depth.txt") << depth_list_;
  std::ofstream(p / "labels.csv") << label_rows_;
  std::ofstream cam(p / "camera.yaml");
  cam.precision(10);
  cam << "fx: " << camera_.fx << "\nfy: " << camera_.fy << "\ncx: " << camera_.cx << "\ncy: " << camera_.cy
      << "\nwidth: " << camera_.width << "\nheight: " << camera_.height << "\ndepth_scale: " << depth_scale_ << "\n";
}

}  // namespace rgbd

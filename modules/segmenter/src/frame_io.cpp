#include "rgbd/segmenter/frame_io.hpp"

#include <filesystem>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <unordered_map>

namespace rgbd {

namespace {

// The blob's points as XYZRGBL whatever fields it has: no colour is grey
// (0xFF808080), no label is 0.
pcl::PointCloud<pcl::PointXYZRGBL> labelledCloud(const pcl::PCLPointCloud2& blob, bool has_label, bool has_rgb) {
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  if (has_label && has_rgb) {
    pcl::fromPCLPointCloud2(blob, cloud);
    return cloud;
  }
  pcl::PointCloud<pcl::PointXYZRGBA> c;
  if (has_rgb) {
    pcl::fromPCLPointCloud2(blob, c);
  } else {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    pcl::copyPointCloud(xyz, c);
    for (auto& p : c.points) p.rgba = 0xFF808080u;
  }
  cloud.width = c.width;
  cloud.height = c.height;
  cloud.points.resize(c.size());
  for (size_t i = 0; i < c.size(); ++i) {
    cloud.points[i].x = c.points[i].x;
    cloud.points[i].y = c.points[i].y;
    cloud.points[i].z = c.points[i].z;
    cloud.points[i].rgba = c.points[i].rgba;
    cloud.points[i].label = 0;
  }
  return cloud;
}

// An unorganized Kinect cloud (mOSD's test43 had its NaNs removed): put each
// point back on the 640x480 grid by projecting it with the Kinect's
// intrinsics; the nearest point wins a pixel.
pcl::PointCloud<pcl::PointXYZRGBL> kinectGrid(const pcl::PointCloud<pcl::PointXYZRGBL>& cloud,
                                               const std::string& path) {
  pcl::PointCloud<pcl::PointXYZRGBL> grid(640, 480);
  for (auto& p : grid.points) {
    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    p.rgba = 0;
    p.label = 0;
  }
  int placed = 0;
  for (const auto& p : cloud.points) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z > 0)) continue;
    const long u = std::lround(525.0 * p.x / p.z + 319.5), v = std::lround(525.0 * p.y / p.z + 239.5);
    if (u < 0 || v < 0 || u >= 640 || v >= 480) continue;
    auto& q = grid(static_cast<int>(u), static_cast<int>(v));
    if (std::isfinite(q.z) && q.z <= p.z) continue;
    q = p;
    ++placed;
  }
  if (placed == 0) throw std::runtime_error(path + ": unorganized cloud has no point in a 640x480 Kinect view");
  return grid;
}

// The organized cloud as a frame (Kinect intrinsics scaled to its width;
// depth in mm, 0 where missing or >= 65 m) and, when wanted, its labels.
RgbdFrame frameOfCloud(const pcl::PointCloud<pcl::PointXYZRGBL>& cloud, const std::string& path, cv::Mat* labels) {
  RgbdFrame frame;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  frame.color = cv::Mat(h, w, CV_8UC3);
  frame.depth = cv::Mat::zeros(h, w, CV_16UC1);
  frame.camera.width = w;
  frame.camera.height = h;
  frame.camera.fx = frame.camera.fy = 525.0 * w / 640.0;
  frame.camera.cx = (w - 1) / 2.0;
  frame.camera.cy = (h - 1) / 2.0;
  frame.source = path;
  if (labels) *labels = cv::Mat::zeros(h, w, CV_16UC1);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const auto& p = cloud.points[r * w + c];
      frame.color.at<cv::Vec3b>(r, c) = cv::Vec3b((p.rgba >> 16) & 0xFF, (p.rgba >> 8) & 0xFF, p.rgba & 0xFF);
      if (std::isfinite(p.z) && p.z > 0 && p.z < 65.0f)
        frame.depth.at<uint16_t>(r, c) = static_cast<uint16_t>(std::lround(p.z * 1000.0f));
      if (labels) labels->at<uint16_t>(r, c) = static_cast<uint16_t>(std::min<uint32_t>(p.label, 65535));
    }
  }
  return frame;
}

}  // namespace

RgbdFrame loadPcdFrame(const std::string& path, cv::Mat* labels) {
  // PCL's reader never returns on a folder (it spins at 100% CPU).
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": does not exist or is not a file");
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(path, blob) < 0) throw std::runtime_error(path + ": cannot read as a PCD file");
  bool has_label = false, has_rgb = false;
  for (const auto& f : blob.fields) {
    has_label = has_label || f.name == "label";
    has_rgb = has_rgb || f.name == "rgb" || f.name == "rgba";
  }
  pcl::PointCloud<pcl::PointXYZRGBL> cloud = labelledCloud(blob, has_label, has_rgb);
  if (blob.height <= 1) cloud = kinectGrid(cloud, path);
  // A cloud without a label field leaves *labels as the caller had it.
  return frameOfCloud(cloud, path, has_label ? labels : nullptr);
}

cv::Mat overlayLabels(const cv::Mat& rgb, const cv::Mat& labels) {
  cv::Mat bgr;
  if (rgb.empty()) {
    bgr = cv::Mat(labels.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  } else {
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  }
  cv::Mat out = bgr.clone();
  std::unordered_map<uint16_t, cv::Vec3b> colours;
  auto colour = [&](uint16_t l) {
    auto it = colours.find(l);
    if (it != colours.end()) return it->second;
    // A well-spread colour per label (golden-ratio hue steps).
    const double hue = std::fmod(l * 0.618033988749895, 1.0);
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue * 180, 220, 255)), col;
    cv::cvtColor(hsv, col, cv::COLOR_HSV2BGR);
    return colours[l] = col.at<cv::Vec3b>(0, 0);
  };
  for (int r = 0; r < labels.rows && r < out.rows; ++r) {
    for (int c = 0; c < labels.cols && c < out.cols; ++c) {
      const uint16_t l = labels.at<uint16_t>(r, c);
      if (!l) continue;
      const cv::Vec3b k = colour(l);
      cv::Vec3b& px = out.at<cv::Vec3b>(r, c);
      const bool border = (c + 1 < labels.cols && labels.at<uint16_t>(r, c + 1) != l) ||
                          (r + 1 < labels.rows && labels.at<uint16_t>(r + 1, c) != l);
      for (int ch = 0; ch < 3; ++ch) px[ch] = border ? 255 : static_cast<uint8_t>((px[ch] + 2 * k[ch]) / 3);
    }
  }
  return out;
}

}  // namespace rgbd

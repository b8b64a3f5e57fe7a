#include "rgbd/pcd_frame.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace rgbd {

namespace {

using LabelledCloud = pcl::PointCloud<pcl::PointXYZRGBL>;

std::runtime_error pcdError(const std::string& path, const std::string& why) {
  return std::runtime_error("PCD '" + path + "' " + why);
}

// The blob's points as XYZRGBL whatever fields it has: no colour is grey, no label is 0. Only the
// fields the file has are asked for, so PCL prints no "failed to find match" warnings.
LabelledCloud labelledCloud(const pcl::PCLPointCloud2& blob, bool has_label, bool has_rgb) {
  LabelledCloud cloud;
  if (has_label && has_rgb) {
    pcl::fromPCLPointCloud2(blob, cloud);
  } else if (has_rgb) {
    pcl::PointCloud<pcl::PointXYZRGBA> c;
    pcl::fromPCLPointCloud2(blob, c);
    pcl::copyPointCloud(c, cloud);
  } else {
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    pcl::copyPointCloud(xyz, cloud);
    for (auto& p : cloud.points) p.rgba = 0xFF808080u;
  }
  return cloud;
}

bool validPoint(const pcl::PointXYZRGBL& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z > 0.0f;
}

// An unorganized cloud back on the camera's grid: each point projected, the nearest wins a pixel.
LabelledCloud onCameraGrid(const LabelledCloud& cloud, const CameraModel& cam, const std::string& path) {
  LabelledCloud grid(cam.width, cam.height);
  for (auto& p : grid.points) {
    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    p.rgba = 0;
    p.label = 0;
  }
  int placed = 0;
  for (const auto& p : cloud.points) {
    double u = 0, v = 0;
    if (!validPoint(p) || !cam.project(p.getVector3fMap(), u, v)) continue;
    const long c = std::lround(u), r = std::lround(v);
    if (c < 0 || r < 0 || c >= cam.width || r >= cam.height) continue;
    auto& q = grid(static_cast<int>(c), static_cast<int>(r));
    if (std::isfinite(q.z) && q.z <= p.z) continue;
    q = p;
    ++placed;
  }
  if (placed == 0)
    throw pcdError(path, "is unorganized and has no point in a " + std::to_string(cam.width) + "x" +
                             std::to_string(cam.height) + " view");
  return grid;
}

}  // namespace

CameraModel estimateIntrinsics(const cv::Mat& xyz) {
  // Two independent 1-D regressions: u against x/z, v against y/z.
  double su = 0, sa = 0, saa = 0, sau = 0, sv = 0, sb = 0, sbb = 0, sbv = 0;
  int64_t n = 0;
  for (int v = 0; v < xyz.rows; ++v) {
    const cv::Vec3f* row = xyz.ptr<cv::Vec3f>(v);
    for (int u = 0; u < xyz.cols; ++u) {
      const cv::Vec3f& p = row[u];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !(p[2] > 0.0f)) continue;
      const double a = p[0] / p[2], b = p[1] / p[2];
      su += u; sa += a; saa += a * a; sau += a * u;
      sv += v; sb += b; sbb += b * b; sbv += b * v;
      ++n;
    }
  }
  if (n < 100) throw std::runtime_error("cannot estimate intrinsics: only " + std::to_string(n) + " valid points");
  CameraModel cam;
  cam.fx = (n * sau - sa * su) / (n * saa - sa * sa);
  cam.cx = (su - cam.fx * sa) / n;
  cam.fy = (n * sbv - sb * sv) / (n * sbb - sb * sb);
  cam.cy = (sv - cam.fy * sb) / n;
  cam.width = xyz.cols;
  cam.height = xyz.rows;
  if (!cam.problem().empty()) throw std::runtime_error("cannot estimate intrinsics: " + cam.problem());
  return cam;
}

std::vector<std::string> pcdFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().extension() == ".pcd") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

RgbdFrame loadPcdFrame(const std::string& path, const PcdReadOptions& options, cv::Mat* labels) {
  // First pass: the file. PCL's reader never returns on a folder (it spins at 100% CPU).
  if (!std::filesystem::exists(path)) throw pcdError(path, "does not exist");
  if (!std::filesystem::is_regular_file(path)) throw pcdError(path, "is not a file");
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // PCL prints its own complaint to stderr; ours is the one-line reason.
  if (reader.read(path, blob) < 0) throw pcdError(path, "cannot be read as a PCD file");
  bool has_label = false, has_rgb = false;
  for (const auto& f : blob.fields) {
    has_label = has_label || f.name == "label";
    has_rgb = has_rgb || f.name == "rgb" || f.name == "rgba";
  }
  LabelledCloud cloud = labelledCloud(blob, has_label, has_rgb);
  // Second pass: the pixel grid.
  if (cloud.height <= 1 || cloud.width <= 1) {
    if (!options.reproject_unorganized)
      throw pcdError(path, "is not organized (" + std::to_string(cloud.width) + "x" + std::to_string(cloud.height) +
                               "): a frame needs the sensor's pixel grid");
    cloud = onCameraGrid(cloud, options.camera ? *options.camera : CameraModel{}, path);
  }
  // Third pass: depth, colour, labels and the points for the intrinsics.
  RgbdFrame frame;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  frame.color.create(h, w, CV_8UC3);
  frame.depth = cv::Mat::zeros(h, w, CV_16UC1);
  frame.source = path;
  cv::Mat xyz(h, w, CV_32FC3);
  const bool want_labels = labels && has_label;
  if (want_labels) *labels = cv::Mat::zeros(h, w, CV_16UC1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const auto& p = cloud.points[r * w + c];
      frame.color.at<cv::Vec3b>(r, c) = cv::Vec3b((p.rgba >> 16) & 0xFF, (p.rgba >> 8) & 0xFF, p.rgba & 0xFF);
      const bool valid = validPoint(p);
      if (valid) frame.depth.at<uint16_t>(r, c) = static_cast<uint16_t>(std::min(std::round(p.z * 1000.0), 65535.0));
      xyz.at<cv::Vec3f>(r, c) = valid ? cv::Vec3f(p.x, p.y, p.z) : cv::Vec3f(NAN, NAN, NAN);
      if (want_labels) labels->at<uint16_t>(r, c) = static_cast<uint16_t>(std::min<uint32_t>(p.label, 65535));
    }
  if (options.camera) {
    frame.camera = *options.camera;
    frame.camera.width = w;
    frame.camera.height = h;
  } else {
    try {
      frame.camera = estimateIntrinsics(xyz);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("PCD '" + path + "': " + e.what() + "; give the intrinsics");
    }
  }
  return frame;
}

}  // namespace rgbd

// Helpers shared by the segmenter's passes: colours, statistics, tolerances, output.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "segmenter_internal.hpp"

namespace rgbd::detail {

std::vector<cv::Vec3f> labOf(const Cloud& cloud) {
  cv::Mat rgb(1, static_cast<int>(cloud.size()), CV_8UC3);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const uint32_t c = cloud.points[i].rgba;
    rgb.at<cv::Vec3b>(0, static_cast<int>(i)) = cv::Vec3b((c >> 16) & 0xFF, (c >> 8) & 0xFF, c & 0xFF);
  }
  std::vector<cv::Vec3f> lab(cloud.size());
  if (cloud.empty()) return lab;
  cv::Mat lab8;
  cv::cvtColor(rgb, lab8, cv::COLOR_RGB2Lab);  // 8-bit: L*255/100, a+128, b+128
  for (size_t i = 0; i < cloud.size(); ++i) {
    const cv::Vec3b v = lab8.at<cv::Vec3b>(0, static_cast<int>(i));
    lab[i] = cv::Vec3f(v[0] * (100.0f / 255.0f), v[1] - 128.0f, v[2] - 128.0f);
  }
  return lab;
}

void Accumulator::add(int index, const CloudPoint& p, const cv::Vec3f& l) {
  const Eigen::Vector3d x(p.x, p.y, p.z);
  ++n;
  sum += x;
  sum2 += x * x.transpose();
  lab += cv::Vec3d(l[0], l[1], l[2]);
  points.push_back(index);
}

void Accumulator::addPixel(int u0, int v0, int u1, int v1) {
  umin = std::min(umin, u0);
  vmin = std::min(vmin, v0);
  umax = std::max(umax, u1);
  vmax = std::max(vmax, v1);
}

Segment makeSegment(int id, const Accumulator& a, const Cloud& cloud, const std::vector<Plane>& planes, int fw, int fh) {
  Segment s;
  s.id = id;
  s.num_points = a.n;
  const Eigen::Vector3d mean = a.sum / a.n;
  s.centroid = mean.cast<float>();
  float r2 = 0;
  for (int i : a.points) r2 = std::max(r2, (cloud.points[i].getVector3fMap() - s.centroid).squaredNorm());
  s.radius = std::sqrt(r2);
  const Eigen::Matrix3d cov = a.sum2 / a.n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
  s.extent = Eigen::Vector3f(2 * std::sqrt(ev[2]), 2 * std::sqrt(ev[1]), 2 * std::sqrt(ev[0]));
  if (!planes.empty()) s.support_height = planes.front().signedDistance(s.centroid);
  s.mean_lab = cv::Vec3f(a.lab[0] / a.n, a.lab[1] / a.n, a.lab[2] / a.n);
  const int u0 = std::clamp(a.umin, 0, std::max(0, fw - 1)), v0 = std::clamp(a.vmin, 0, std::max(0, fh - 1));
  const int u1 = std::clamp(a.umax, u0, std::max(0, fw - 1)), v1 = std::clamp(a.vmax, v0, std::max(0, fh - 1));
  s.bbox = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  return s;
}

std::vector<std::pair<int, int>> bySize(const std::vector<std::pair<int, int>>& sizes_and_roots) {
  std::vector<std::pair<int, int>> order = sizes_and_roots;
  std::sort(order.begin(), order.end(),
            [](auto x, auto y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });
  return order;
}

GridTolerances::GridTolerances(const SegmenterParams& p)
    : min_dot_(static_cast<float>(p.normal_dot_threshold)),
      dist_(static_cast<float>(p.distance_threshold)),
      zref_(static_cast<float>(p.normal_reference_depth)) {
  // Beyond normal_reference_depth the quantised depth at 7 m turns normals by
  // tens of degrees between neighbours: a bag there fell apart below min_points.
  if (zref_ > 0) {
    const double angle0 = std::acos(std::clamp(p.normal_dot_threshold, -1.0, 1.0));
    for (int k = 0; k <= 400; ++k) {
      const double z = 0.05 * k;
      dot_by_z_.push_back(static_cast<float>(std::cos(std::min(angle0 * std::max(1.0, z / zref_), M_PI / 3))));
    }
  }
}

bool GridTolerances::continuous(const CloudPoint& p, const CloudPoint& q) const {
  constexpr float kGrazing = 4.0f;
  const float t = distanceAt(p.z);
  const Eigen::Vector3f d = q.getVector3fMap() - p.getVector3fMap();
  const float d2 = d.squaredNorm();
  if (d2 < t * t) return true;
  if (!(d2 < kGrazing * kGrazing * t * t)) return false;
  return std::fabs(normalOf(p).dot(d)) < 0.5f * t && std::fabs(normalOf(q).dot(d)) < 0.5f * t;  // NaN fails
}

Segmentation emptySegmentation(const FilteredCloud& fc, bool paper_mode, int label_step, int rows, int cols) {
  Segmentation out;
  out.utime = fc.utime;
  out.seq = fc.seq;
  out.frame_width = fc.frame_width;
  out.frame_height = fc.frame_height;
  out.paper_mode = paper_mode;
  out.label_step = label_step;
  out.labels = cv::Mat::zeros(rows, cols, CV_16UC1);
  return out;
}

Segmentation gridSegments(const FilteredCloud& fc, const std::vector<uint8_t>& usable, const std::vector<cv::Vec3f>& lab,
                          const SegmenterParams& params, const std::vector<Plane>& planes, DisjointSets& sets) {
  const Cloud& cloud = *fc.cloud;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height), n = w * h;
  const int step = fc.grid_step;
  std::unordered_map<int, Accumulator> comps;
  for (int i = 0; i < n; ++i) {
    if (!usable[i]) continue;
    const int root = sets.find(i);
    if (sets.setSize(root) < params.min_points) continue;
    if (params.max_points > 0 && sets.setSize(root) > params.max_points) continue;
    Accumulator& a = comps[root];
    a.add(i, cloud.points[i], lab[i]);
    const int c = i % w, r = i / w;
    a.addPixel(c * step, r * step, c * step + step - 1, r * step + step - 1);
  }
  std::vector<std::pair<int, int>> sizes;
  for (const auto& [root, a] : comps) sizes.emplace_back(a.n, root);
  const auto order = bySize(sizes);
  Segmentation out = emptySegmentation(fc, false, step, h, w);
  const int max_id = std::min<int>(static_cast<int>(order.size()), 65535);
  for (int k = 0; k < max_id; ++k) {
    const Accumulator& a = comps[order[k].second];
    out.segments.push_back(makeSegment(k + 1, a, cloud, planes, fc.frame_width, fc.frame_height));
    for (int i : a.points) out.labels.at<uint16_t>(i / w, i % w) = static_cast<uint16_t>(k + 1);
  }
  return out;
}

}  // namespace rgbd::detail

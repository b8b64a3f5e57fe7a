#include "rgbd/segmenter/segmenter.hpp"

#include <pcl/search/kdtree.h>

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <unordered_map>

#include "rgbd/config.hpp"
#include "rgbd/segmenter/disjoint_sets.hpp"

namespace rgbd {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

bool finitePoint(const CloudPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

/// CIE L*a*b* (D65) of every point's colour, via OpenCV's 8-bit conversion.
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

float labDistance2(const cv::Vec3f& a, const cv::Vec3f& b) {
  const cv::Vec3f d = a - b;
  return d.dot(d);
}

Eigen::Vector3f normalOf(const CloudPoint& p) { return {p.normal_x, p.normal_y, p.normal_z}; }

/// Normals agree, or one of them is unknown (then the other criteria decide).
bool normalsAgree(const CloudPoint& p, const CloudPoint& q, float min_dot) {
  const float dot = p.normal_x * q.normal_x + p.normal_y * q.normal_y + p.normal_z * q.normal_z;
  return !(dot < min_dot);  // NaN passes
}

/// Per-component statistics -> Segment values.
struct Accumulator {
  int n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
  cv::Vec3d lab{0, 0, 0};
  int umin = std::numeric_limits<int>::max(), vmin = std::numeric_limits<int>::max(), umax = -1, vmax = -1;
  std::vector<int> points;
  void add(int index, const CloudPoint& p, const cv::Vec3f& l) {
    const Eigen::Vector3d x(p.x, p.y, p.z);
    ++n;
    sum += x;
    sum2 += x * x.transpose();
    lab += cv::Vec3d(l[0], l[1], l[2]);
    points.push_back(index);
  }
  void addPixel(int u0, int v0, int u1, int v1) {
    umin = std::min(umin, u0);
    vmin = std::min(vmin, v0);
    umax = std::max(umax, u1);
    vmax = std::max(vmax, v1);
  }
};

Segment makeSegment(int id, const Accumulator& a, const Cloud& cloud, const std::vector<Plane>& planes, int fw,
                    int fh) {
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

uint64_t pairKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

}  // namespace

std::string SegmenterParams::problem() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!pos(distance_threshold) || distance_threshold > 1)
    return "distance_threshold must be in (0, 1] metres, got " + std::to_string(distance_threshold);
  if (!std::isfinite(normal_dot_threshold) || normal_dot_threshold < -1 || normal_dot_threshold > 1)
    return "normal_dot_threshold must be in [-1, 1], got " + std::to_string(normal_dot_threshold);
  if (!std::isfinite(normal_reference_depth) || normal_reference_depth < 0 || normal_reference_depth > 20)
    return "normal_reference_depth must be in [0, 20] metres (0 = off), got " + std::to_string(normal_reference_depth);
  if (!pos(lab_threshold) || lab_threshold > 400) return "lab_threshold must be in (0, 400], got " + std::to_string(lab_threshold);
  if (min_points < 1) return "min_points must be >= 1, got " + std::to_string(min_points);
  if (max_points < 0 || (max_points > 0 && max_points < min_points))
    return "max_points must be 0 (no limit) or >= min_points, got " + std::to_string(max_points);
  if (!pos(plane_min_area) || plane_min_area > 1000) return "plane_min_area must be in (0, 1000] m^2, got " + std::to_string(plane_min_area);
  if (!pos(plane_distance) || plane_distance > 1) return "plane_distance must be in (0, 1] metres, got " + std::to_string(plane_distance);
  if (!pos(plane_angle) || plane_angle > 90) return "plane_angle must be in (0, 90] degrees, got " + std::to_string(plane_angle);
  if (max_planes < 0 || max_planes > 20) return "max_planes must be in 0..20, got " + std::to_string(max_planes);
  if (plane_iterations < 1 || plane_iterations > 100000) return "plane_iterations must be in 1..100000";
  if (merge_min_edges < 1) return "merge_min_edges must be >= 1, got " + std::to_string(merge_min_edges);
  if (!(merge_min_continuity >= 0 && merge_min_continuity <= 1)) return "merge_min_continuity must be in [0, 1]";
  if (!(merge_max_concave >= 0 && merge_max_concave <= 1)) return "merge_max_concave must be in [0, 1]";
  if (!(merge_distance_factor >= 1 && merge_distance_factor <= 10)) return "merge_distance_factor must be in [1, 10]";
  if (!(concavity_tolerance >= 0 && concavity_tolerance <= 2)) return "concavity_tolerance must be in [0, 2]";
  if (!pos(splat_size) || splat_size > 1) return "splat_size must be in (0, 1] metres, got " + std::to_string(splat_size);
  return "";
}

void addSegmenterOptions(CLI::App& app, SegmenterParams& p, const std::string& prefix) {
  auto name = [&](const char* n) { return "--" + prefix + n; };
  app.add_option_function<std::string>(
         name("mode"), [&p](const std::string& m) { p.paper_mode = (m == "paper"); },
         "fast (organized grid, planes removed, merging) or paper (k-d tree + union-find, report 3.2)")
      ->check(CLI::IsMember({"fast", "paper"}))
      ->default_str("fast");
  app.add_option(name("distance-threshold"), p.distance_threshold,
                 "metres between joined neighbours (fast: times max(1, z^2))")->capture_default_str();
  app.add_option(name("normal-dot-threshold"), p.normal_dot_threshold, "minimum dot product of joined normals")
      ->capture_default_str();
  app.add_option(name("normal-reference-depth"), p.normal_reference_depth,
                 "fast: metres beyond which the normal angle tolerance grows with depth (0 = fixed)")
      ->capture_default_str();
  app.add_option(name("lab-threshold"), p.lab_threshold, "maximum CIE76 Lab distance of joined neighbours")
      ->capture_default_str();
  app.add_option(name("min-points"), p.min_points, "cloud points; smaller segments are dropped")->capture_default_str();
  app.add_option(name("max-points"), p.max_points, "cloud points; larger segments are dropped (0 = no limit)")
      ->capture_default_str();
  app.add_option(name("remove-planes"), p.remove_planes, "fast: remove large planes before segmenting")
      ->capture_default_str();
  app.add_option(name("plane-min-area"), p.plane_min_area, "fast: square metres; smaller planes stay")
      ->capture_default_str();
  app.add_option(name("plane-distance"), p.plane_distance, "fast: plane inlier distance at 1 m, metres")
      ->capture_default_str();
  app.add_option(name("plane-angle"), p.plane_angle, "fast: plane inlier normal angle, degrees")->capture_default_str();
  app.add_option(name("max-planes"), p.max_planes, "fast: planes removed at most")->capture_default_str();
  app.add_option(name("plane-iterations"), p.plane_iterations, "fast: RANSAC hypotheses per plane")
      ->capture_default_str();
  app.add_option(name("merge"), p.merge, "fast: merge adjacent segments across continuous, non-concave boundaries")
      ->capture_default_str();
  app.add_option(name("merge-min-edges"), p.merge_min_edges, "fast: continuous boundary grid edges needed to merge")
      ->capture_default_str();
  app.add_option(name("merge-min-continuity"), p.merge_min_continuity,
                 "fast: fraction of the shared boundary that must be continuous")->capture_default_str();
  app.add_option(name("merge-max-concave"), p.merge_max_concave,
                 "fast: largest fraction of concave edges on a merged boundary")->capture_default_str();
  app.add_option(name("merge-distance-factor"), p.merge_distance_factor,
                 "fast: boundary edges up to this many distance thresholds apart count as continuous")
      ->capture_default_str();
  app.add_option(name("concavity-tolerance"), p.concavity_tolerance,
                 "fast: (n_p-n_q).(p-q)/|p-q| below minus this is concave")->capture_default_str();
  app.add_option(name("splat-size"), p.splat_size, "paper: metres covered by one point in the label image")
      ->capture_default_str();
}

SegmenterParams loadSegmenterParams(const std::string& yaml_file) {
  SegmenterParams params;
  CLI::App app("segmenter config");
  addSegmenterOptions(app, params);
  loadYamlOptions(app, yaml_file);
  return params;
}

Segmenter::Segmenter(const SegmenterParams& params) : params_(params) {
  if (const std::string why = params_.problem(); !why.empty()) throw std::invalid_argument("segmenter: " + why);
  // OpenCV builds its 8-bit Lab tables on first use (~0.2 s): pay it here, not on the first frame.
  cv::Mat rgb(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)), lab;
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);
}

Segmentation Segmenter::compute(const FilteredCloud& cloud) {
  planes_.clear();
  if (!cloud.cloud || cloud.cloud->empty()) {
    Segmentation out;
    out.utime = cloud.utime;
    out.seq = cloud.seq;
    out.frame_width = cloud.frame_width;
    out.frame_height = cloud.frame_height;
    out.paper_mode = params_.paper_mode;
    const int step = cloud.organized() ? cloud.grid_step : 1;
    out.label_step = step;
    out.labels = cv::Mat::zeros((cloud.frame_height + step - 1) / step, (cloud.frame_width + step - 1) / step, CV_16UC1);
    return out;
  }
  if (!params_.paper_mode && cloud.organized()) return computeOrganized(cloud);
  return computeUnorganized(cloud);
}

Segmentation Segmenter::computeOrganized(const FilteredCloud& fc) {
  const Cloud& cloud = *fc.cloud;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  const int n = w * h;
  const int step = fc.grid_step;
  std::vector<uint8_t> usable(n, 0);  // 1 = valid point not on a removed plane
  for (int i = 0; i < n; ++i) usable[i] = finitePoint(cloud.points[i]) ? 1 : 0;

  // --- Plane removal: RANSAC on a sparse sample, then every grid point within
  // the (depth-scaled) distance and normal angle of the plane is marked.
  if (params_.remove_planes) {
    std::mt19937 rng(12345);  // fixed: the same frame always gives the same segments
    const float cos_angle = static_cast<float>(std::cos(params_.plane_angle * M_PI / 180.0));
    const float pd = static_cast<float>(params_.plane_distance);
    const double pixel_area = double(step) * step / (fc.camera.fx * fc.camera.fy);
    for (int k = 0; k < params_.max_planes; ++k) {
      // ~2000 evenly spread points score the hypotheses: enough to find a
      // plane of plane_min_area, and cheap (the full grid is only swept once).
      std::vector<int> sample;
      for (int i = 0; i < n; ++i)
        if (usable[i] && std::isfinite(cloud.points[i].normal_x)) sample.push_back(i);
      if (sample.size() > 2000) {
        const size_t stride = sample.size() / 2000;
        size_t m = 0;
        for (size_t j = 0; j < sample.size(); j += stride) sample[m++] = sample[j];
        sample.resize(m);
      }
      if (sample.size() < 30) break;
      auto inlier = [&](const Plane& pl, const CloudPoint& p) {
        const float z2 = std::max(1.0f, p.z * p.z);
        if (std::fabs(pl.signedDistance(p.getVector3fMap())) > pd * z2) return false;
        return !(std::fabs(normalOf(p).dot(pl.normal)) < cos_angle);
      };
      Plane best;
      std::uniform_int_distribution<size_t> pick(0, sample.size() - 1);
      for (int it = 0; it < params_.plane_iterations; ++it) {
        const Eigen::Vector3f a = cloud.points[sample[pick(rng)]].getVector3fMap();
        const Eigen::Vector3f b = cloud.points[sample[pick(rng)]].getVector3fMap();
        const Eigen::Vector3f c = cloud.points[sample[pick(rng)]].getVector3fMap();
        Eigen::Vector3f nrm = (b - a).cross(c - a);
        if (!(nrm.norm() > 1e-9f)) continue;
        nrm.normalize();
        Plane pl;
        pl.normal = nrm;
        pl.d = -nrm.dot(a);
        if (pl.d < 0) {
          pl.normal = -pl.normal;
          pl.d = -pl.d;
        }
        int count = 0;
        for (int i : sample) count += inlier(pl, cloud.points[i]) ? 1 : 0;
        if (count > best.inliers) {
          best = pl;
          best.inliers = count;
        }
      }
      if (best.inliers < 3) break;
      // Least-squares refinement on the sample's inliers.
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      Eigen::Matrix3d s2 = Eigen::Matrix3d::Zero();
      int m = 0;
      for (int i : sample) {
        if (!inlier(best, cloud.points[i])) continue;
        const Eigen::Vector3d x = cloud.points[i].getVector3fMap().cast<double>();
        mean += x;
        s2 += x * x.transpose();
        ++m;
      }
      mean /= m;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s2 / m - mean * mean.transpose());
      Plane refined;
      refined.normal = eig.eigenvectors().col(0).cast<float>();
      refined.d = -refined.normal.dot(mean.cast<float>());
      if (refined.d < 0) {
        refined.normal = -refined.normal;
        refined.d = -refined.d;
      }
      // Mark the inliers on the whole grid and measure the plane's area.
      std::vector<int> members;
      double area = 0;
      for (int i = 0; i < n; ++i) {
        if (!usable[i]) continue;
        const CloudPoint& p = cloud.points[i];
        if (!inlier(refined, p)) continue;
        members.push_back(i);
        const float cosv = std::fabs(refined.normal.dot(p.getVector3fMap().normalized()));
        area += pixel_area * p.z * p.z / std::max(0.2f, cosv);
      }
      if (area < params_.plane_min_area) break;  // the largest plane left is an object face
      refined.inliers = static_cast<int>(members.size());
      refined.area = static_cast<float>(area);
      for (int i : members) usable[i] = 0;
      planes_.push_back(refined);
    }
  }

  // --- Connected components with the three criteria on 4-neighbours.
  const std::vector<cv::Vec3f> lab = labOf(cloud);
  const float min_dot = static_cast<float>(params_.normal_dot_threshold);
  const float lab2 = static_cast<float>(params_.lab_threshold * params_.lab_threshold);
  const float dist = static_cast<float>(params_.distance_threshold);
  // Beyond normal_reference_depth the angle tolerance grows with z (capped at 60
  // degrees): at 7 m the quantised depth turns normals by tens of degrees between
  // neighbours, and a bag there fell apart into pieces below min_points. A table
  // in 5 cm steps keeps acos/cos out of the loop.
  const float zref = static_cast<float>(params_.normal_reference_depth);
  std::vector<float> dot_by_z;
  if (zref > 0) {
    const double angle0 = std::acos(std::clamp(params_.normal_dot_threshold, -1.0, 1.0));
    for (int k = 0; k <= 400; ++k) {
      const double z = 0.05 * k;
      dot_by_z.push_back(static_cast<float>(std::cos(std::min(angle0 * std::max(1.0, z / zref), M_PI / 3))));
    }
  }
  auto minDotAt = [&](float z) {
    if (dot_by_z.empty() || !(z > zref)) return min_dot;
    return dot_by_z[std::min<size_t>(dot_by_z.size() - 1, static_cast<size_t>(z * 20.0f))];
  };
  // Close in space; or, on a surface seen at a grazing angle (grid neighbours
  // far apart in depth), up to kGrazing times farther when each point lies on
  // the other's tangent plane. An occlusion edge fails both: the points are
  // far apart and off each other's plane.
  constexpr float kGrazing = 4.0f;
  auto continuous = [&](const CloudPoint& p, const CloudPoint& q) {
    const float z2 = std::max(1.0f, p.z * p.z);
    const float t = dist * z2;
    const Eigen::Vector3f d = q.getVector3fMap() - p.getVector3fMap();
    const float d2 = d.squaredNorm();
    if (d2 < t * t) return true;
    if (!(d2 < kGrazing * kGrazing * t * t)) return false;
    return std::fabs(normalOf(p).dot(d)) < 0.5f * t && std::fabs(normalOf(q).dot(d)) < 0.5f * t;  // NaN fails
  };
  DisjointSets sets(n);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int i = r * w + c;
      if (!usable[i]) continue;
      const CloudPoint& p = cloud.points[i];
      for (int j : {c + 1 < w ? i + 1 : -1, r + 1 < h ? i + w : -1}) {
        if (j < 0 || !usable[j]) continue;
        const CloudPoint& q = cloud.points[j];
        if (continuous(p, q) && normalsAgree(p, q, minDotAt(p.z)) && labDistance2(lab[i], lab[j]) < lab2)
          sets.unite(i, j);
      }
    }
  }

  // --- Merging: boundary statistics between adjacent components.
  if (params_.merge) {
    struct Boundary {
      int total = 0, continuous = 0, concave = 0;
    };
    std::unordered_map<uint64_t, Boundary> boundaries;
    const float tol = static_cast<float>(params_.concavity_tolerance);
    const float merge_factor = static_cast<float>(params_.merge_distance_factor);
    // Across a convex crease seen at step 2 the neighbours can be a few
    // thresholds apart; the boundary test may allow merge_distance_factor x.
    auto continuousWithin = [&](const CloudPoint& p, const CloudPoint& q, float factor) {
      const float t = factor * dist * std::max(1.0f, p.z * p.z);
      return (p.getVector3fMap() - q.getVector3fMap()).squaredNorm() < t * t;
    };
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const int i = r * w + c;
        if (!usable[i]) continue;
        const int ri = sets.find(i);
        for (int j : {c + 1 < w ? i + 1 : -1, r + 1 < h ? i + w : -1}) {
          if (j < 0 || !usable[j]) continue;
          const int rj = sets.find(j);
          if (ri == rj) continue;
          Boundary& b = boundaries[pairKey(ri, rj)];
          ++b.total;
          const CloudPoint& p = cloud.points[i];
          const CloudPoint& q = cloud.points[j];
          if (!continuous(p, q) && !(merge_factor > 1 && continuousWithin(p, q, merge_factor))) continue;
          ++b.continuous;
          const Eigen::Vector3f d = p.getVector3fMap() - q.getVector3fMap();
          const float len = d.norm();
          const float convexity = (normalOf(p) - normalOf(q)).dot(d) / std::max(len, 1e-6f);
          if (convexity < -tol) ++b.concave;  // NaN (unknown normal) is not concave
        }
      }
    }
    std::vector<std::pair<int, int>> to_merge;
    for (const auto& [key, b] : boundaries) {
      if (b.continuous < params_.merge_min_edges) continue;
      if (b.continuous < params_.merge_min_continuity * b.total) continue;
      if (b.concave > params_.merge_max_concave * b.continuous) continue;
      to_merge.emplace_back(static_cast<int>(key >> 32), static_cast<int>(key & 0xFFFFFFFFu));
    }
    for (auto [a, b] : to_merge) sets.unite(a, b);
  }

  // --- Components -> segments, largest first.
  std::unordered_map<int, Accumulator> comps;
  for (int i = 0; i < n; ++i) {
    if (!usable[i]) continue;
    const int root = sets.find(i);
    if (sets.setSize(root) < params_.min_points) continue;
    if (params_.max_points > 0 && sets.setSize(root) > params_.max_points) continue;
    Accumulator& a = comps[root];
    a.add(i, cloud.points[i], lab[i]);
    const int c = i % w, r = i / w;
    a.addPixel(c * step, r * step, c * step + step - 1, r * step + step - 1);
  }
  std::vector<std::pair<int, int>> order;  // (size, root)
  for (const auto& [root, a] : comps) order.emplace_back(a.n, root);
  std::sort(order.begin(), order.end(), [](auto x, auto y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });

  Segmentation out;
  out.utime = fc.utime;
  out.seq = fc.seq;
  out.frame_width = fc.frame_width;
  out.frame_height = fc.frame_height;
  out.paper_mode = false;
  out.label_step = step;
  out.labels = cv::Mat::zeros(h, w, CV_16UC1);
  const int max_id = std::min<int>(static_cast<int>(order.size()), 65535);
  for (int k = 0; k < max_id; ++k) {
    const Accumulator& a = comps[order[k].second];
    out.segments.push_back(makeSegment(k + 1, a, cloud, planes_, fc.frame_width, fc.frame_height));
    for (int i : a.points) out.labels.at<uint16_t>(i / w, i % w) = static_cast<uint16_t>(k + 1);
  }
  return out;
}

Segmentation Segmenter::computeUnorganized(const FilteredCloud& fc) {
  // Keep finite points only (an organized cloud handed to the paper path has NaNs).
  Cloud::Ptr pts(new Cloud);
  pts->reserve(fc.cloud->size());
  for (const CloudPoint& p : fc.cloud->points)
    if (finitePoint(p)) pts->push_back(p);
  pts->width = static_cast<uint32_t>(pts->size());
  pts->height = 1;
  pts->is_dense = true;
  Segmentation out;
  out.utime = fc.utime;
  out.seq = fc.seq;
  out.frame_width = fc.frame_width;
  out.frame_height = fc.frame_height;
  out.paper_mode = true;
  out.label_step = 1;
  out.labels = cv::Mat::zeros(fc.frame_height, fc.frame_width, CV_16UC1);
  const int n = static_cast<int>(pts->size());
  if (n == 0) return out;

  const std::vector<cv::Vec3f> lab = labOf(*pts);
  const float min_dot = static_cast<float>(params_.normal_dot_threshold);
  const float lab2 = static_cast<float>(params_.lab_threshold * params_.lab_threshold);
  pcl::search::KdTree<CloudPoint> tree;
  tree.setInputCloud(pts);
  DisjointSets sets(n);
  std::vector<int> idx;
  std::vector<float> d2;
  for (int i = 0; i < n; ++i) {
    tree.radiusSearch(pts->points[i], params_.distance_threshold, idx, d2);
    for (int j : idx) {
      if (j <= i) continue;  // each pair once
      if (normalsAgree(pts->points[i], pts->points[j], min_dot) && labDistance2(lab[i], lab[j]) < lab2) sets.unite(i, j);
    }
  }
  std::unordered_map<int, Accumulator> comps;
  const CameraModel& cam = fc.camera;
  for (int i = 0; i < n; ++i) {
    const int root = sets.find(i);
    if (sets.setSize(root) < params_.min_points) continue;
    if (params_.max_points > 0 && sets.setSize(root) > params_.max_points) continue;
    Accumulator& a = comps[root];
    a.add(i, pts->points[i], lab[i]);
    double u, v;
    if (cam.project(pts->points[i].getVector3fMap(), u, v) && cam.contains(u, v)) {
      const int iu = static_cast<int>(u), iv = static_cast<int>(v);
      a.addPixel(iu, iv, iu, iv);
    }
  }
  std::vector<std::pair<int, int>> order;
  for (const auto& [root, a] : comps) order.emplace_back(a.n, root);
  std::sort(order.begin(), order.end(), [](auto x, auto y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });
  // Label image: each point covers a splat_size square, nearer points drawn last.
  std::vector<std::pair<float, int>> draw;  // (z, point)
  std::vector<int> point_id(n, 0);
  const int max_id = std::min<int>(static_cast<int>(order.size()), 65535);
  for (int k = 0; k < max_id; ++k) {
    const Accumulator& a = comps[order[k].second];
    Segment s = makeSegment(k + 1, a, *pts, planes_, fc.frame_width, fc.frame_height);
    if (a.umax < 0) s.bbox = cv::Rect(0, 0, 1, 1);  // no point projects into the frame
    out.segments.push_back(s);
    for (int i : a.points) {
      point_id[i] = k + 1;
      draw.emplace_back(pts->points[i].z, i);
    }
  }
  std::sort(draw.begin(), draw.end(), [](auto a, auto b) { return a.first > b.first; });
  for (auto [z, i] : draw) {
    double u, v;
    if (!cam.project(pts->points[i].getVector3fMap(), u, v)) continue;
    const int half = std::max(0, static_cast<int>(std::lround(0.5 * params_.splat_size * cam.fx / z)));
    const int u0 = std::max(0, static_cast<int>(u) - half), u1 = std::min(fc.frame_width - 1, static_cast<int>(u) + half);
    const int v0 = std::max(0, static_cast<int>(v) - half), v1 = std::min(fc.frame_height - 1, static_cast<int>(v) + half);
    for (int vv = v0; vv <= v1; ++vv)
      for (int uu = u0; uu <= u1; ++uu) out.labels.at<uint16_t>(vv, uu) = static_cast<uint16_t>(point_id[i]);
  }
  return out;
}

cv::Mat fullResolutionLabels(const Segmentation& s, const cv::Mat& depth) {
  cv::Mat full = cv::Mat::zeros(s.frame_height, s.frame_width, CV_16UC1);
  if (s.labels.empty()) return full;
  const int step = std::max(1, s.label_step);
  for (int v = 0; v < s.frame_height; ++v) {
    const int r = std::min(v / step, s.labels.rows - 1);
    const uint16_t* src = s.labels.ptr<uint16_t>(r);
    uint16_t* dst = full.ptr<uint16_t>(v);
    const uint16_t* d = (!depth.empty() && depth.size() == full.size()) ? depth.ptr<uint16_t>(v) : nullptr;
    for (int u = 0; u < s.frame_width; ++u) {
      const int c = std::min(u / step, s.labels.cols - 1);
      dst[u] = (d && d[u] == 0) ? 0 : src[c];
    }
  }
  return full;
}

}  // namespace rgbd

#pragma once
// Shared by the segmenter's passes (not installed): point helpers, the
// per-component accumulator and the fast mode's passes over the organized grid.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "rgbd/segmenter/disjoint_sets.hpp"
#include "rgbd/segmenter/segmenter.hpp"

namespace rgbd {
namespace detail {

inline bool finitePoint(const CloudPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
inline Eigen::Vector3f normalOf(const CloudPoint& p) { return {p.normal_x, p.normal_y, p.normal_z}; }
inline float labDistance2(const cv::Vec3f& a, const cv::Vec3f& b) {
  const cv::Vec3f d = a - b;
  return d.dot(d);
}
/// Normals agree, or one of them is unknown (then the other criteria decide).
inline bool normalsAgree(const CloudPoint& p, const CloudPoint& q, float min_dot) {
  const float dot = p.normal_x * q.normal_x + p.normal_y * q.normal_y + p.normal_z * q.normal_z;
  return !(dot < min_dot);  // NaN passes
}

/// A concave grid edge: (n_p - n_q).(p - q)/|p - q| below -cut (cut > 0; an unknown normal is not concave).
inline bool concaveEdge(const CloudPoint& p, const CloudPoint& q, float cut) {
  if (!(cut > 0)) return false;
  const Eigen::Vector3f d = p.getVector3fMap() - q.getVector3fMap();
  return (normalOf(p) - normalOf(q)).dot(d) < -cut * std::max(d.norm(), 1e-6f);
}

/// CIE L*a*b* (D65) of every point's colour, via OpenCV's 8-bit conversion.
std::vector<cv::Vec3f> labOf(const Cloud& cloud);

/// Per-component statistics -> Segment values.
struct Accumulator {
  int n = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum2 = Eigen::Matrix3d::Zero();
  cv::Vec3d lab{0, 0, 0};
  int umin = std::numeric_limits<int>::max(), vmin = std::numeric_limits<int>::max(), umax = -1, vmax = -1;
  std::vector<int> points;
  void add(int index, const CloudPoint& p, const cv::Vec3f& l);
  void addPixel(int u0, int v0, int u1, int v1);
};
Segment makeSegment(int id, const Accumulator& a, const Cloud& cloud, const std::vector<Plane>& planes, int fw, int fh);
/// (size, root) of the accumulated components, largest first (ties by root: deterministic).
std::vector<std::pair<int, int>> bySize(const std::vector<std::pair<int, int>>& sizes_and_roots);

/// The depth-adaptive tolerances of fast mode, computed once per frame.
class GridTolerances {
 public:
  explicit GridTolerances(const SegmenterParams& p);
  /// Minimum dot of joined normals at depth z (metres): beyond normal_reference_depth
  /// the angle grows in proportion to z, capped at 60 degrees.
  float minDotAt(float z) const {
    if (dot_by_z_.empty() || !(z > zref_)) return min_dot_;
    return dot_by_z_[std::min<size_t>(dot_by_z_.size() - 1, static_cast<size_t>(z * 20.0f))];
  }
  /// distance_threshold * max(1, z^2), metres.
  float distanceAt(float z) const { return dist_ * std::max(1.0f, z * z); }
  /// Close in space; or, on a surface seen at a grazing angle (grid neighbours
  /// far apart in depth), up to kGrazing times farther when each point lies on
  /// the other's tangent plane. An occlusion edge fails both.
  bool continuous(const CloudPoint& p, const CloudPoint& q) const;

 private:
  float min_dot_, dist_, zref_;
  std::vector<float> dot_by_z_;  // 5 cm steps: keeps acos/cos out of the loops
};

/// A segmentation of `fc` with no segments yet: its stamps, and an all-zero rows x cols label image.
Segmentation emptySegmentation(const FilteredCloud& fc, bool paper_mode, int label_step, int rows, int cols);
/// Marks large planes' inliers unusable (RANSAC on a sparse sample, least-squares refit); returns them, largest first.
std::vector<Plane> removePlanes(const FilteredCloud& fc, const SegmenterParams& params, std::vector<uint8_t>& usable);
/// Marks unusable the usable points within `distance` x max(1, z) metres of a removed plane that
/// touch an unusable grid point through at most `width` such points (an object's foot on the
/// plane, a strip of grid points); distance 0 = nothing.
void removePlaneFeet(const FilteredCloud& fc, const std::vector<Plane>& planes, double distance, int width,
                     std::vector<uint8_t>& usable);
/// Union-find over 4-neighbours passing the report's three criteria.
void connectGrid(const Cloud& cloud, const std::vector<uint8_t>& usable, const std::vector<cv::Vec3f>& lab,
                 const SegmenterParams& params, const GridTolerances& tol, DisjointSets& sets);
/// Report 5.3: joins adjacent components across continuous, mostly non-concave boundaries.
void mergeBoundaries(const Cloud& cloud, const std::vector<uint8_t>& usable, const SegmenterParams& params,
                     const GridTolerances& tol, DisjointSets& sets);
/// Patch centres c with unit normals n are further apart along the normals than their angle and
/// step_slack metres explain: a step between near-parallel surfaces (an occlusion), no connection.
bool isStep(const Eigen::Vector3f& ca, const Eigen::Vector3f& na, const Eigen::Vector3f& cb, const Eigen::Vector3f& nb,
            float step_slack);
/// LCCP's test between patch centres c and unit normals n (toward the camera): convex and sane, or a
/// concave crease shallower than cos_tolerance.
bool convexConnection(const Eigen::Vector3f& ca, const Eigen::Vector3f& na, const Eigen::Vector3f& cb,
                      const Eigen::Vector3f& nb, float cos_tolerance, bool sanity);
/// LCCP on the grid: components cut into patches, patches joined across convex or smooth edges.
void mergeConvex(const Cloud& cloud, const std::vector<uint8_t>& usable, const SegmenterParams& params,
                 const GridTolerances& tol, DisjointSets& sets);
/// Components -> segments (largest = id 1) and the label image on the cloud's grid.
Segmentation gridSegments(const FilteredCloud& fc, const std::vector<uint8_t>& usable, const std::vector<cv::Vec3f>& lab,
                          const SegmenterParams& params, const std::vector<Plane>& planes, DisjointSets& sets);

}  // namespace detail
}  // namespace rgbd

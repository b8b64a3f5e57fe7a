// Fast mode, pass 1: large planes (floor, walls, table tops) removed by RANSAC.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "segmenter_internal.hpp"

namespace rgbd::detail {
namespace {

/// ~2000 evenly spread usable points with normals: enough to find a plane of
/// plane_min_area, and cheap (the full grid is only swept once per plane).
std::vector<int> sparseSample(const Cloud& cloud, const std::vector<uint8_t>& usable) {
  std::vector<int> sample;
  for (size_t i = 0; i < usable.size(); ++i)
    if (usable[i] && std::isfinite(cloud.points[i].normal_x)) sample.push_back(static_cast<int>(i));
  if (sample.size() > 2000) {
    const size_t stride = sample.size() / 2000;
    size_t m = 0;
    for (size_t j = 0; j < sample.size(); j += stride) sample[m++] = sample[j];
    sample.resize(m);
  }
  return sample;
}

Plane towardCamera(const Eigen::Vector3f& normal, const Eigen::Vector3f& on_plane) {
  Plane pl;
  pl.normal = normal;
  pl.d = -normal.dot(on_plane);
  if (pl.d < 0) {
    pl.normal = -pl.normal;
    pl.d = -pl.d;
  }
  return pl;
}

/// The sample's points, normals and distance tolerances side by side: the RANSAC
/// loop tests every hypothesis against all of them, and the cloud's 48-byte
/// points scattered over the grid made that loop most of the segmenter's time.
struct SampleArrays {
  std::vector<float> x, y, z, nx, ny, nz, tol;
  SampleArrays(const Cloud& cloud, const std::vector<int>& sample, float plane_distance) {
    for (std::vector<float>* v : {&x, &y, &z, &nx, &ny, &nz, &tol}) v->reserve(sample.size());
    for (int i : sample) {
      const CloudPoint& p = cloud.points[i];
      x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
      nx.push_back(p.normal_x), ny.push_back(p.normal_y), nz.push_back(p.normal_z);
      tol.push_back(plane_distance * std::max(1.0f, p.z * p.z));
    }
  }
  /// Inliers of `pl` (the same test as removePlanes' inlier(), in the same float
  /// arithmetic), stopping once they can no longer exceed `to_beat`.
  int inliers(const Plane& pl, float cos_angle, int to_beat) const {
    const int n = static_cast<int>(x.size());
    const float a = pl.normal.x(), b = pl.normal.y(), c = pl.normal.z(), d = pl.d;
    int count = 0;
    // Branch-free blocks (the compiler vectorises them), the early stop between blocks.
    constexpr int kBlock = 128;
    for (int i0 = 0; i0 < n; i0 += kBlock) {
      if (count + (n - i0) <= to_beat) return count;
      const int i1 = std::min(n, i0 + kBlock);
      for (int i = i0; i < i1; ++i) {
        const float dist = (a * x[i] + b * y[i]) + c * z[i] + d;
        const float cosn = (nx[i] * a + ny[i] * b) + nz[i] * c;
        count += (std::fabs(dist) <= tol[i]) & !(std::fabs(cosn) < cos_angle);
      }
    }
    return count;
  }
};

}  // namespace

std::vector<Plane> removePlanes(const FilteredCloud& fc, const SegmenterParams& params, std::vector<uint8_t>& usable) {
  std::vector<Plane> planes;
  if (!params.remove_planes) return planes;
  const Cloud& cloud = *fc.cloud;
  const int n = static_cast<int>(usable.size());
  std::mt19937 rng(12345);  // fixed: the same frame always gives the same segments
  const float cos_angle = static_cast<float>(std::cos(params.plane_angle * M_PI / 180.0));
  const float pd = static_cast<float>(params.plane_distance);
  const double pixel_area = double(fc.grid_step) * fc.grid_step / (fc.camera.fx * fc.camera.fy);
  auto inlier = [&](const Plane& pl, const CloudPoint& p) {
    const float z2 = std::max(1.0f, p.z * p.z);
    if (std::fabs(pl.signedDistance(p.getVector3fMap())) > pd * z2) return false;
    return !(std::fabs(normalOf(p).dot(pl.normal)) < cos_angle);
  };
  // The search runs on `searchable`: the usable points less the object faces it found on the way.
  // The plane with the most sample inliers can be a near object's face (seg10's chair back, 0.09 m^2)
  // while the desk top behind it (0.75 m^2) has fewer pixels; stopping there left the desk top in
  // and a bag standing on it joined the desk. A face stays usable: it is an object.
  std::vector<uint8_t> searchable = usable;
  int faces = 0;
  for (int k = 0; k < params.max_planes;) {
    const std::vector<int> sample = sparseSample(cloud, searchable);
    if (sample.size() < 30) break;
    const SampleArrays arrays(cloud, sample, pd);
    Plane best;
    std::uniform_int_distribution<size_t> pick(0, sample.size() - 1);
    for (int it = 0; it < params.plane_iterations; ++it) {
      const Eigen::Vector3f a = cloud.points[sample[pick(rng)]].getVector3fMap();
      const Eigen::Vector3f b = cloud.points[sample[pick(rng)]].getVector3fMap();
      const Eigen::Vector3f c = cloud.points[sample[pick(rng)]].getVector3fMap();
      const Eigen::Vector3f nrm = (b - a).cross(c - a);
      if (!(nrm.norm() > 1e-9f)) continue;
      Plane pl = towardCamera(nrm.normalized(), a);
      pl.inliers = arrays.inliers(pl, cos_angle, best.inliers);
      if (pl.inliers > best.inliers) best = pl;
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
    Plane refined = towardCamera(eig.eigenvectors().col(0).cast<float>(), mean.cast<float>());
    // Mark the inliers on the whole grid and measure the plane's area.
    std::vector<int> members;
    double area = 0;
    for (int i = 0; i < n; ++i) {
      if (!searchable[i]) continue;
      const CloudPoint& p = cloud.points[i];
      if (!inlier(refined, p)) continue;
      members.push_back(i);
      const float cosv = std::fabs(refined.normal.dot(p.getVector3fMap().normalized()));
      area += pixel_area * p.z * p.z / std::max(0.2f, cosv);
    }
    if (area < params.plane_min_area) {  // an object's face
      if (faces++ >= params.plane_face_skips) break;
      for (int i : members) searchable[i] = 0;
      continue;
    }
    refined.inliers = static_cast<int>(members.size());
    refined.area = static_cast<float>(area);
    for (int i : members) usable[i] = searchable[i] = 0;
    planes.push_back(refined);
    ++k;
  }
  return planes;
}

void removePlaneFeet(const FilteredCloud& fc, const std::vector<Plane>& planes, double distance, int width,
                     std::vector<uint8_t>& usable) {
  if (!(distance > 0) || width < 1 || planes.empty()) return;
  const Cloud& cloud = *fc.cloud;
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  // First pass: the usable points near a removed plane.
  std::vector<uint8_t> near(usable.size(), 0);
  for (size_t i = 0; i < usable.size(); ++i) {
    if (!usable[i]) continue;
    const CloudPoint& p = cloud.points[i];
    const float tol = static_cast<float>(distance) * std::max(1.0f, p.z);  // a strip of pixels: grows with z
    near[i] = std::any_of(planes.begin(), planes.end(),
                          [&](const Plane& pl) { return std::fabs(pl.signedDistance(p.getVector3fMap())) <= tol; });
  }
  // Second pass: seeds, the near points with an unusable 4-neighbour (the plane, or no depth).
  std::vector<int> frontier;
  auto seed = [&](int i, int j) { return near[i] && !usable[j]; };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if ((u > 0 && seed(i, i - 1)) || (u + 1 < w && seed(i, i + 1)) || (v > 0 && seed(i, i - w)) ||
          (v + 1 < h && seed(i, i + w))) {
        near[i] = 2;  // reached
        frontier.push_back(i);
      }
    }
  // Third pass: grow through near points, one grid step a round for `width` rounds (the seeds are
  // the first); all that is reached goes with the plane. Without the bound, a bag leaning on a wall
  // at a shallow angle stays within the tolerance far from its foot and would go with the wall.
  std::vector<int> next;
  for (int round = 0; round < width && !frontier.empty(); ++round) {
    next.clear();
    for (const int i : frontier) {
      usable[i] = 0;
      const int u = i % w, v = i / w;
      for (const int j : {u > 0 ? i - 1 : -1, u + 1 < w ? i + 1 : -1, v > 0 ? i - w : -1, v + 1 < h ? i + w : -1})
        if (j >= 0 && near[j] == 1) near[j] = 2, next.push_back(j);
    }
    frontier.swap(next);
  }
}

}  // namespace rgbd::detail

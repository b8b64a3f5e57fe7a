// Fast mode, passes 2-3: connected components on the grid, then report 5.3's merging.
#include <unordered_map>

#include "segmenter_internal.hpp"

namespace rgbd::detail {
namespace {

uint64_t pairKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

}  // namespace

void connectGrid(const Cloud& cloud, const std::vector<uint8_t>& usable, const std::vector<cv::Vec3f>& lab,
                 const SegmenterParams& params, const GridTolerances& tol, DisjointSets& sets) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  const float lab2 = static_cast<float>(params.lab_threshold * params.lab_threshold);
  const float concave_cut = static_cast<float>(params.grid_concavity);
  // A crease's normals are blended over a few grid points, so each edge across it
  // bends a little; only a line of such edges separates, while noise cuts at random.
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int i = r * w + c;
      if (!usable[i]) continue;
      const CloudPoint& p = cloud.points[i];
      for (int j : {c + 1 < w ? i + 1 : -1, r + 1 < h ? i + w : -1}) {
        if (j < 0 || !usable[j]) continue;
        const CloudPoint& q = cloud.points[j];
        if (tol.continuous(p, q) && normalsAgree(p, q, tol.minDotAt(p.z)) && labDistance2(lab[i], lab[j]) < lab2 &&
            !concaveEdge(p, q, concave_cut))
          sets.unite(i, j);
      }
    }
  }
}

void mergeBoundaries(const Cloud& cloud, const std::vector<uint8_t>& usable, const SegmenterParams& params,
                     const GridTolerances& tol, DisjointSets& sets) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  struct Boundary {
    int total = 0, continuous = 0, concave = 0;
  };
  std::unordered_map<uint64_t, Boundary> boundaries;
  const float concave_tol = static_cast<float>(params.concavity_tolerance);
  const float merge_factor = static_cast<float>(params.merge_distance_factor);
  // Across a convex crease seen at step 2 the neighbours can be a few
  // thresholds apart; the boundary test may allow merge_distance_factor x.
  auto continuousWithin = [&](const CloudPoint& p, const CloudPoint& q, float factor) {
    const float t = factor * tol.distanceAt(p.z);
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
        if (!tol.continuous(p, q) && !(merge_factor > 1 && continuousWithin(p, q, merge_factor))) continue;
        ++b.continuous;
        const Eigen::Vector3f d = p.getVector3fMap() - q.getVector3fMap();
        const float convexity = (normalOf(p) - normalOf(q)).dot(d) / std::max(d.norm(), 1e-6f);
        if (convexity < -concave_tol) ++b.concave;  // NaN (unknown normal) is not concave
      }
    }
  }
  std::vector<std::pair<int, int>> to_merge;
  for (const auto& [key, b] : boundaries) {
    if (b.continuous < params.merge_min_edges) continue;
    if (b.continuous < params.merge_min_continuity * b.total) continue;
    if (b.concave > params.merge_max_concave * b.continuous) continue;
    to_merge.emplace_back(static_cast<int>(key >> 32), static_cast<int>(key & 0xFFFFFFFFu));
  }
  for (auto [a, b] : to_merge) sets.unite(a, b);
}

}  // namespace rgbd::detail

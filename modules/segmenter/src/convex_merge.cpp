// Fast mode, convexity pass: LCCP's local convexity (Stein et al., CVPR 2014)
// on the organized grid. Each component of the grid pass is cut into patches
// by a square tiling; adjacent patches are joined when the connection is
// convex or smooth, cut where it is concave, and objects are the connected
// components of the joined patches (a union-find over patches).
#include <unordered_map>

#include "segmenter_internal.hpp"

namespace rgbd::detail {
namespace {

struct Patch {
  int rep = -1;  ///< a grid point of the patch
  int n = 0, nn = 0;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero(), normal_sum = Eigen::Vector3f::Zero();
  Eigen::Vector3f centre() const { return sum / static_cast<float>(n); }
};

/// Patch index of every usable point (-1 elsewhere): tile x component.
std::vector<int> cutPatches(const Cloud& cloud, const std::vector<uint8_t>& usable, int tile, DisjointSets& sets,
                            std::vector<Patch>& patches) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  std::vector<int> patch(usable.size(), -1);
  std::vector<std::pair<int, int>> local;  // (component root, patch) in the current tile: a handful
  for (int r0 = 0; r0 < h; r0 += tile) {
    for (int c0 = 0; c0 < w; c0 += tile) {
      local.clear();
      for (int r = r0; r < std::min(h, r0 + tile); ++r) {
        for (int c = c0; c < std::min(w, c0 + tile); ++c) {
          const int i = r * w + c;
          if (!usable[i]) continue;
          const int root = sets.find(i);
          auto it = std::find_if(local.begin(), local.end(), [root](auto x) { return x.first == root; });
          if (it == local.end()) {
            local.emplace_back(root, static_cast<int>(patches.size()));
            patches.emplace_back();
            patches.back().rep = i;
            it = local.end() - 1;
          }
          Patch& p = patches[it->second];
          patch[i] = it->second;
          const CloudPoint& q = cloud.points[i];
          ++p.n;
          p.sum += q.getVector3fMap();
          if (std::isfinite(q.normal_x)) {
            ++p.nn;
            p.normal_sum += normalOf(q);
          }
        }
      }
    }
  }
  return patch;
}

}  // namespace

bool convexConnection(const Eigen::Vector3f& ca, const Eigen::Vector3f& na, const Eigen::Vector3f& cb,
                      const Eigen::Vector3f& nb, float cos_tolerance, float step_slack, bool sanity) {
  const Eigen::Vector3f d = ca - cb;  // LCCP's vec_t_to_s, a = source
  const float len = d.norm();
  if (!(len > 1e-6f)) return true;
  const float cos_normals = std::clamp(na.dot(nb), -1.0f, 1.0f);
  const Eigen::Vector3f cross = na.cross(nb);
  // A step between near-parallel patches (an occlusion, a box on a box edge-on) is no connection.
  if (std::min(std::fabs(d.dot(na)), std::fabs(d.dot(nb))) > cross.norm() * len + step_slack) return false;
  const bool convex = (na - nb).dot(d) > 0;
  if (!convex) return cos_normals > cos_tolerance;  // a concave crease is tolerated when shallow
  if (!sanity) return true;
  // LCCP's sanity criterion: convexity means nothing when the centres' vector runs along the crease.
  const float normal_angle = std::acos(cos_normals) * 180.0f / static_cast<float>(M_PI);
  const float cos_int = std::fabs(cross.dot(d)) / std::max(1e-9f, cross.norm() * len);
  const float intersect_angle = std::acos(std::clamp(cos_int, 0.0f, 1.0f)) * 180.0f / static_cast<float>(M_PI);
  const float threshold = 60.0f / (1.0f + std::exp(-0.25f * (normal_angle - 25.0f)));
  return !(intersect_angle < threshold);
}

void mergeConvex(const Cloud& cloud, const std::vector<uint8_t>& usable, const SegmenterParams& params,
                 const GridTolerances& tol, DisjointSets& sets) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  std::vector<Patch> patches;
  const std::vector<int> patch = cutPatches(cloud, usable, params.convex_patch, sets, patches);
  // Grid edges between patches that are continuous in space.
  std::unordered_map<uint64_t, int> edges;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int i = r * w + c;
      if (patch[i] < 0) continue;
      for (int j : {c + 1 < w ? i + 1 : -1, r + 1 < h ? i + w : -1}) {
        if (j < 0 || patch[j] < 0 || patch[j] == patch[i]) continue;
        if (!tol.continuous(cloud.points[i], cloud.points[j])) continue;
        const int a = std::min(patch[i], patch[j]), b = std::max(patch[i], patch[j]);
        ++edges[(uint64_t(uint32_t(a)) << 32) | uint32_t(b)];
      }
    }
  }
  const double angle0 = params.convex_tolerance * M_PI / 180.0;
  const float zref = static_cast<float>(params.normal_reference_depth);
  DisjointSets objects(patches.size());
  for (const auto& [key, count] : edges) {
    if (count < params.convex_min_edges) continue;
    const Patch& a = patches[key >> 32];
    const Patch& b = patches[key & 0xFFFFFFFFu];
    const bool known = a.nn > 0 && b.nn > 0 && a.normal_sum.norm() > 0 && b.normal_sum.norm() > 0;
    bool join = !known;  // unknown normals: continuity decides
    if (known) {
      const Eigen::Vector3f ca = a.centre(), cb = b.centre();
      const float z = 0.5f * (ca.z() + cb.z());
      // Depth-adaptive like the grid pass: Kinect normals get noisier with z.
      const double angle = std::min(angle0 * ((zref > 0 && z > zref) ? z / zref : 1.0), M_PI / 3);
      join = convexConnection(ca, a.normal_sum.normalized(), cb, b.normal_sum.normalized(),
                              static_cast<float>(std::cos(angle)), tol.distanceAt(z), params.convex_sanity);
    }
    if (join) objects.unite(static_cast<int>(key >> 32), static_cast<int>(key & 0xFFFFFFFFu));
  }
  // Objects replace the components: a point joins its patch's object.
  sets.reset(usable.size());
  std::vector<int> object_rep(patches.size(), -1);
  for (size_t k = 0; k < patches.size(); ++k) {
    const int root = objects.find(static_cast<int>(k));
    if (object_rep[root] < 0) object_rep[root] = patches[k].rep;
  }
  for (size_t i = 0; i < usable.size(); ++i)
    if (patch[i] >= 0) sets.unite(static_cast<int>(i), object_rep[objects.find(patch[i])]);
}

}  // namespace rgbd::detail

// Fast mode, convexity pass: LCCP's local convexity (Stein et al., CVPR 2014)
// on the organized grid. Each component of the grid pass (smooth, one colour)
// is cut into patches by a square tiling; where patches of two components
// touch, their centres and mean normals say whether the connection is convex
// or smooth (join) or concave (cut). The components are joined (union-find)
// when the joining connections hold enough of their shared edges. A component
// itself is never split: a bowl's inside is concave yet one smooth surface.
#include <unordered_map>

#include "segmenter_internal.hpp"

namespace rgbd::detail {
namespace {

struct Patch {
  int rep = -1;   ///< a grid point of the patch
  int tile = -1;  ///< index of its tile, row-major
  int n = 0, nn = 0;
  Eigen::Vector3f sum = Eigen::Vector3f::Zero(), normal_sum = Eigen::Vector3f::Zero();
  Eigen::Vector3f vote_normal_sum = Eigen::Vector3f::Zero();  ///< normal_sum, widened when the patch is small
  Eigen::Vector3f centre() const { return sum / static_cast<float>(n); }
};

/// Patch index of every usable point (-1 elsewhere): tile x component.
std::vector<int> cutPatches(const Cloud& cloud, const std::vector<uint8_t>& usable, int tile, DisjointSets& sets,
                            std::vector<Patch>& patches) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  std::vector<int> patch(usable.size(), -1);
  std::vector<std::pair<int, int>> local;  // (component root, patch) in the current tile: a handful
  const int tiles_wide = (w + tile - 1) / tile;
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
            patches.back().tile = (r0 / tile) * tiles_wide + c0 / tile;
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

uint64_t pairKey(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

uint64_t tileKey(int tile, int root) { return (uint64_t(uint32_t(tile)) << 32) | uint32_t(root); }

/// The normals that vote: a patch under `support` points is a corner of a
/// component that the tiling clipped, and one or two points' normals scatter
/// 20-30 degrees on a flat face (mOSD test55), more than convex_tolerance, so
/// the connections along a clipped boundary voted to cut. Such a patch adds its
/// component's patches in the 4 tiles beside it (diagonal ones reached past
/// the bag of seg07 into its cabinet).
void widenSmallPatchNormals(std::vector<Patch>& patches, DisjointSets& sets, int tiles_wide, int support) {
  for (Patch& p : patches) p.vote_normal_sum = p.normal_sum;
  if (support <= 1) return;  // off: no patch is small, and no map to build
  std::unordered_map<uint64_t, int> at;  // (tile, component root) -> patch: one patch each
  for (int k = 0; k < static_cast<int>(patches.size()); ++k)
    at[tileKey(patches[k].tile, sets.find(patches[k].rep))] = k;
  for (Patch& p : patches) {
    if (p.n >= support) continue;
    const int root = sets.find(p.rep), tr = p.tile / tiles_wide, tc = p.tile % tiles_wide;
    for (auto [dr, dc] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
      if (tr + dr < 0 || tc + dc < 0 || tc + dc >= tiles_wide) continue;
      const auto it = at.find(tileKey((tr + dr) * tiles_wide + tc + dc, root));
      if (it != at.end()) p.vote_normal_sum += patches[it->second].normal_sum;
    }
  }
}

/// After the objects are formed: components under `fragment` points (the strip
/// of blended normals along a crease, a face's last rows at the table) join the
/// larger neighbour they share most continuous edges with; decided on the sizes
/// before any joins, so a fragment never bridges two objects.
void absorbFragments(const Cloud& cloud, const std::vector<uint8_t>& usable, int fragment, const GridTolerances& tol,
                     DisjointSets& sets) {
  const int w = static_cast<int>(cloud.width), h = static_cast<int>(cloud.height);
  std::unordered_map<uint64_t, int> shared;  // (fragment root, neighbour root) -> edges
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int i = r * w + c;
      if (!usable[i]) continue;
      for (int j : {c + 1 < w ? i + 1 : -1, r + 1 < h ? i + w : -1}) {
        if (j < 0 || !usable[j]) continue;
        const int ri = sets.find(i), rj = sets.find(j);
        if (ri == rj || !tol.continuous(cloud.points[i], cloud.points[j])) continue;
        const int si = sets.setSize(ri), sj = sets.setSize(rj);
        if (si < fragment && sj > si) ++shared[(uint64_t(uint32_t(ri)) << 32) | uint32_t(rj)];
        if (sj < fragment && si > sj) ++shared[(uint64_t(uint32_t(rj)) << 32) | uint32_t(ri)];
      }
    }
  }
  std::unordered_map<int, std::pair<int, int>> best;  // fragment -> (edges, neighbour)
  for (const auto& [key, n] : shared) {
    auto& b = best[static_cast<int>(key >> 32)];
    const int other = static_cast<int>(key & 0xFFFFFFFFu);
    if (n > b.first || (n == b.first && other < b.second)) b = {n, other};
  }
  for (const auto& [frag, b] : best) sets.unite(frag, b.second);
}

/// The depth step that near-parallel patches may have and still join: the patch centres' noise
/// (Kinect's grows with z^2), far below the grid's neighbour distance, which lets a bag in front of
/// a cabinet of its colour touch it.
float stepSlack(const SegmenterParams& params, float z) {
  return static_cast<float>(params.convex_step) * std::max(1.0f, z * z);
}

}  // namespace

bool isStep(const Eigen::Vector3f& ca, const Eigen::Vector3f& na, const Eigen::Vector3f& cb, const Eigen::Vector3f& nb,
            float step_slack) {
  const Eigen::Vector3f d = ca - cb;
  return std::min(std::fabs(d.dot(na)), std::fabs(d.dot(nb))) > na.cross(nb).norm() * d.norm() + step_slack;
}

bool convexConnection(const Eigen::Vector3f& ca, const Eigen::Vector3f& na, const Eigen::Vector3f& cb,
                      const Eigen::Vector3f& nb, float cos_tolerance, bool sanity) {
  const Eigen::Vector3f d = ca - cb;  // LCCP's vec_t_to_s, a = source
  const float len = d.norm();
  if (!(len > 1e-6f)) return true;
  const float cos_normals = std::clamp(na.dot(nb), -1.0f, 1.0f);
  const Eigen::Vector3f cross = na.cross(nb);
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
  widenSmallPatchNormals(patches, sets, (w + params.convex_patch - 1) / params.convex_patch,
                         params.convex_patch_support);
  // Grid edges, continuous in space, between patches of different components.
  std::unordered_map<uint64_t, int> edges;
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const int i = r * w + c;
      if (patch[i] < 0) continue;
      for (int j : {c + 1 < w ? i + 1 : -1, r + 1 < h ? i + w : -1}) {
        if (j < 0 || patch[j] < 0 || patch[j] == patch[i] || sets.find(i) == sets.find(j)) continue;
        if (!tol.continuous(cloud.points[i], cloud.points[j])) continue;
        ++edges[pairKey(patch[i], patch[j])];
      }
    }
  }
  // Each patch connection votes, by its edges, for joining or cutting its two components.
  struct Votes {
    int join = 0, cut = 0;
  };
  std::unordered_map<uint64_t, Votes> votes;
  const double angle0 = params.convex_tolerance * M_PI / 180.0;
  const float zref = static_cast<float>(params.normal_reference_depth);
  for (const auto& [key, count] : edges) {
    const Patch& a = patches[key >> 32];
    const Patch& b = patches[key & 0xFFFFFFFFu];
    if (!(a.nn > 0 && b.nn > 0 && a.normal_sum.norm() > 0 && b.normal_sum.norm() > 0 &&
          a.vote_normal_sum.norm() > 0 && b.vote_normal_sum.norm() > 0))
      continue;
    const Eigen::Vector3f ca = a.centre(), cb = b.centre();
    const float z = 0.5f * (ca.z() + cb.z());
    // Depth-adaptive like the grid pass: Kinect normals get noisier with z.
    const double angle = std::min(angle0 * ((zref > 0 && z > zref) ? z / zref : 1.0), M_PI / 3);
    // A step between near-parallel patches (an occlusion, a box on a box edge-on) is no connection:
    // a property of the two surfaces where they meet, so on the patches' own normals.
    const bool join =
        !isStep(ca, a.normal_sum.normalized(), cb, b.normal_sum.normalized(), stepSlack(params, z)) &&
        convexConnection(ca, a.vote_normal_sum.normalized(), cb, b.vote_normal_sum.normalized(),
                         static_cast<float>(std::cos(angle)), params.convex_sanity);
    Votes& v = votes[pairKey(sets.find(a.rep), sets.find(b.rep))];
    (join ? v.join : v.cut) += count;
  }
  std::vector<std::pair<int, int>> to_merge;
  for (const auto& [key, v] : votes)
    if (v.join >= params.convex_min_edges && v.cut <= params.merge_max_concave * (v.join + v.cut))
      to_merge.emplace_back(static_cast<int>(key >> 32), static_cast<int>(key & 0xFFFFFFFFu));
  for (auto [a, b] : to_merge) sets.unite(a, b);
  if (params.convex_fragment > 1) absorbFragments(cloud, usable, params.convex_fragment, tol, sets);
}

}  // namespace rgbd::detail

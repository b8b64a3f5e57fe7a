// Paper mode (report 3.1-3.2 literal): k-d tree radius neighbours, the three criteria, union-find.
#include <pcl/search/kdtree.h>

#include <algorithm>

#include "segmenter_internal.hpp"

namespace rgbd {

using detail::Accumulator;
using detail::finitePoint;
using detail::labDistance2;
using detail::labOf;
using detail::makeSegment;
using detail::normalsAgree;

Segmentation Segmenter::computeUnorganized(const FilteredCloud& fc) {
  // Keep finite points only (an organized cloud handed to the paper path has NaNs).
  Cloud::Ptr pts(new Cloud);
  pts->reserve(fc.cloud->size());
  for (const CloudPoint& p : fc.cloud->points)
    if (finitePoint(p)) pts->push_back(p);
  pts->width = static_cast<uint32_t>(pts->size());
  pts->height = 1;
  pts->is_dense = true;
  Segmentation out = detail::emptySegmentation(fc, true, 1, fc.frame_height, fc.frame_width);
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
  std::vector<std::pair<int, int>> sizes;
  for (const auto& [root, a] : comps) sizes.emplace_back(a.n, root);
  const auto order = detail::bySize(sizes);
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

}  // namespace rgbd

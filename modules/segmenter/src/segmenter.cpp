#include "rgbd/segmenter/segmenter.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "rgbd/config.hpp"
#include "segmenter_internal.hpp"

namespace rgbd {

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
  if (plane_face_skips < 0 || plane_face_skips > 20)
    return "plane_face_skips must be in 0..20, got " + std::to_string(plane_face_skips);
  if (!(plane_foot_distance >= 0 && plane_foot_distance <= plane_distance))
    return "plane_foot_distance must be in [0, plane_distance] metres (0 = off), got " + std::to_string(plane_foot_distance);
  if (plane_foot_width < 1 || plane_foot_width > 100)
    return "plane_foot_width must be in 1..100 grid points, got " + std::to_string(plane_foot_width);
  if (merge_min_edges < 1) return "merge_min_edges must be >= 1, got " + std::to_string(merge_min_edges);
  if (!(merge_min_continuity >= 0 && merge_min_continuity <= 1)) return "merge_min_continuity must be in [0, 1]";
  if (!(merge_max_concave >= 0 && merge_max_concave <= 1)) return "merge_max_concave must be in [0, 1]";
  if (!(merge_distance_factor >= 1 && merge_distance_factor <= 10)) return "merge_distance_factor must be in [1, 10]";
  if (!(concavity_tolerance >= 0 && concavity_tolerance <= 2)) return "concavity_tolerance must be in [0, 2]";
  if (!(grid_concavity >= 0 && grid_concavity <= 2)) return "grid_concavity must be in [0, 2] (0 = off)";
  if (convex_patch < 2 || convex_patch > 64) return "convex_patch must be in 2..64 grid points, got " + std::to_string(convex_patch);
  if (!(convex_tolerance >= 0 && convex_tolerance <= 60)) return "convex_tolerance must be in [0, 60] degrees";
  if (convex_patch_support < 0 || convex_patch_support > convex_patch * convex_patch)
    return "convex_patch_support must be in 0..convex_patch^2 grid points (0 = off), got " +
           std::to_string(convex_patch_support);
  if (convex_fragment < 0) return "convex_fragment must be >= 0 (0 = off), got " + std::to_string(convex_fragment);
  if (!(convex_step > 0 && convex_step <= distance_threshold))
    return "convex_step must be in (0, distance_threshold] metres, got " + std::to_string(convex_step);
  if (convex_min_edges < 1) return "convex_min_edges must be >= 1, got " + std::to_string(convex_min_edges);
  if (!pos(splat_size) || splat_size > 1) return "splat_size must be in (0, 1] metres, got " + std::to_string(splat_size);
  return "";
}

namespace {

// Fast mode's plane removal (step 1).
void addPlaneOptions(CLI::App& app, SegmenterParams& p, const std::string& prefix) {
  auto name = [&](const char* n) { return "--" + prefix + n; };
  app.add_option(name("remove-planes"), p.remove_planes, "fast: remove large planes before segmenting")
      ->capture_default_str();
  app.add_option(name("plane-min-area"), p.plane_min_area, "fast: square metres; smaller planes stay")
      ->capture_default_str();
  app.add_option(name("plane-distance"), p.plane_distance, "fast: plane inlier distance at 1 m, metres")
      ->capture_default_str();
  app.add_option(name("plane-angle"), p.plane_angle, "fast: plane inlier normal angle, degrees")->capture_default_str();
  app.add_option(name("plane-foot-distance"), p.plane_foot_distance,
                 "fast: metres at 1 m; points this close to a removed plane that reach it through such points go "
                 "with the plane (an object's foot, whose normals blend into the plane; 0 = off)")
      ->capture_default_str();
  app.add_option(name("plane-foot-width"), p.plane_foot_width,
                 "fast: grid points; the foot strip reaches this far from the plane at most")
      ->capture_default_str();
  app.add_option(name("max-planes"), p.max_planes, "fast: planes removed at most")->capture_default_str();
  app.add_option(name("plane-iterations"), p.plane_iterations, "fast: RANSAC hypotheses per plane")
      ->capture_default_str();
  app.add_option(name("plane-face-skips"), p.plane_face_skips,
                 "fast: planes under plane-min-area (object faces) the search looks past before it stops")
      ->capture_default_str();
}

// Fast mode's merging of adjacent components (step 3, report 5.3).
void addMergeOptions(CLI::App& app, SegmenterParams& p, const std::string& prefix) {
  auto name = [&](const char* n) { return "--" + prefix + n; };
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
}

// Fast mode's concave grid edges and the convexity pass that replaces merging.
void addConvexityOptions(CLI::App& app, SegmenterParams& p, const std::string& prefix) {
  auto name = [&](const char* n) { return "--" + prefix + n; };
  app.add_option(name("convexity"), p.convexity,
                 "fast: join grid patches across convex or smooth connections, split at concave ones (LCCP on the "
                 "grid; replaces merge)")->capture_default_str();
  app.add_option(name("grid-concavity"), p.grid_concavity,
                 "fast: grid neighbours whose (n_p-n_q).(p-q)/|p-q| is below minus this are not joined: a concave "
                 "crease cuts even a smooth one-colour surface (0 = off)")->capture_default_str();
  app.add_option(name("convex-patch"), p.convex_patch, "fast: side of a convexity patch, grid points")
      ->capture_default_str();
  app.add_option(name("convex-tolerance"), p.convex_tolerance,
                 "fast: degrees; a concave connection between patches whose normals differ less is kept")
      ->capture_default_str();
  app.add_option(name("convex-sanity"), p.convex_sanity,
                 "fast: LCCP's sanity check (a convex connection along the crease line is cut)")->capture_default_str();
  app.add_option(name("convex-min-edges"), p.convex_min_edges,
                 "fast: continuous grid edges of joining patch connections two components need")->capture_default_str();
  app.add_option(name("convex-step"), p.convex_step,
                 "fast: metres at 1 m (x max(1, z^2)): near-parallel patches further apart along their normals "
                 "are a step (an occlusion), not joined")
      ->capture_default_str();
  app.add_option(name("convex-patch-support"), p.convex_patch_support,
                 "fast: grid points; a convexity patch with fewer (a corner the tiling clips) adds its component's "
                 "patches in the 4 tiles beside it to its normal (0 = off)")
      ->capture_default_str();
  app.add_option(name("convex-fragment"), p.convex_fragment,
                 "fast: cloud points; after joining, smaller components join their most-connected neighbour (0 = off)")
      ->capture_default_str();
}

}  // namespace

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
  // The fast mode's groups, in the order --help and --print-config list them.
  addPlaneOptions(app, p, prefix);
  addMergeOptions(app, p, prefix);
  addConvexityOptions(app, p, prefix);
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
    const int step = cloud.organized() ? cloud.grid_step : 1;
    return detail::emptySegmentation(cloud, params_.paper_mode, step, (cloud.frame_height + step - 1) / step,
                                     (cloud.frame_width + step - 1) / step);
  }
  if (!params_.paper_mode && cloud.organized()) return computeOrganized(cloud);
  return computeUnorganized(cloud);
}

Segmentation Segmenter::computeOrganized(const FilteredCloud& fc) {
  const Cloud& cloud = *fc.cloud;
  std::vector<uint8_t> usable(cloud.size(), 0);  // 1 = valid point not on a removed plane
  for (size_t i = 0; i < cloud.size(); ++i) usable[i] = detail::finitePoint(cloud.points[i]) ? 1 : 0;
  planes_ = detail::removePlanes(fc, params_, usable);
  detail::removePlaneFeet(fc, planes_, params_.plane_foot_distance, params_.plane_foot_width, usable);
  const std::vector<cv::Vec3f> lab = detail::labOf(cloud);
  const detail::GridTolerances tol(params_);
  DisjointSets sets(cloud.size());
  detail::connectGrid(cloud, usable, lab, params_, tol, sets);
  if (params_.convexity)
    detail::mergeConvex(cloud, usable, params_, tol, sets);
  else if (params_.merge)
    detail::mergeBoundaries(cloud, usable, params_, tol, sets);
  return detail::gridSegments(fc, usable, lab, params_, planes_, sets);
}

namespace {

/// One grid point around a pixel: its label and its raw depth (0 = none).
struct GridSample {
  uint16_t label = 0, depth_mm = 0;
  int du = 0, dv = 0;  ///< pixel offset from the pixel being labelled
};

/// Depth-guided upsampling of one pixel of depth d_mm: of the grid points
/// around it, those whose raw depth matches within the sensor's noise; of
/// those the nearest in the image; with none, the closest in depth. A pixel
/// just off an object's silhouette takes the background's label, not the object's.
uint16_t guidedLabel(const GridSample* g, int n, int d_mm, int step) {
  const int tol_mm = static_cast<int>(std::max<int64_t>(4, int64_t(d_mm) * d_mm / 250000));  // 4 mm to 1 m, then ~z^2
  int best = -1, best_cost = std::numeric_limits<int>::max();
  for (int k = 0; k < n; ++k) {
    if (g[k].depth_mm == 0) continue;
    const int dz = std::abs(int(g[k].depth_mm) - d_mm);
    const int cost = dz <= tol_mm ? g[k].du * g[k].du + g[k].dv * g[k].dv : 4 * step * step + dz;
    if (cost < best_cost) best_cost = cost, best = g[k].label;
  }
  return best < 0 ? g[0].label : static_cast<uint16_t>(best);
}

}  // namespace

cv::Mat fullResolutionLabels(const Segmentation& s, const cv::Mat& depth) {
  cv::Mat full = cv::Mat::zeros(s.frame_height, s.frame_width, CV_16UC1);
  if (s.labels.empty()) return full;
  const int step = std::max(1, s.label_step);
  const bool has_depth = !depth.empty() && depth.size() == full.size() && depth.type() == CV_16UC1;
  const bool guided = step > 1 && has_depth;
  const int rows = s.labels.rows, cols = s.labels.cols;
  for (int v = 0; v < s.frame_height; ++v) {
    const int r0 = std::min(v / step, rows - 1), r1 = std::min(r0 + 1, rows - 1);
    const uint16_t* l0 = s.labels.ptr<uint16_t>(r0);
    const uint16_t* l1 = s.labels.ptr<uint16_t>(r1);
    const uint16_t* d = has_depth ? depth.ptr<uint16_t>(v) : nullptr;
    const bool row1_in = guided && r1 * step < depth.rows;
    const uint16_t* d0 = guided ? depth.ptr<uint16_t>(r0 * step) : nullptr;  // r0 * step <= v
    const uint16_t* d1 = row1_in ? depth.ptr<uint16_t>(r1 * step) : nullptr;
    uint16_t* dst = full.ptr<uint16_t>(v);
    for (int u = 0; u < s.frame_width; ++u) {
      if (d && d[u] == 0) continue;
      const int c0 = std::min(u / step, cols - 1), c1 = std::min(c0 + 1, cols - 1);
      const uint16_t a = l0[c0];
      if (!guided || (a == l0[c1] && a == l1[c0] && a == l1[c1])) {  // one label around: nothing to choose
        dst[u] = a;
        continue;
      }
      // The four grid points around (u, v), the pixel's own block first.
      GridSample g[4];
      int n = 0;
      for (int k = 0; k < 4; ++k) {
        const int c = (k & 1) ? c1 : c0;
        const int gu = c * step;
        const uint16_t* dr = (k & 2) ? d1 : d0;
        if (gu >= depth.cols || dr == nullptr) continue;
        g[n++] = {(k & 2) ? l1[c] : l0[c], dr[gu], gu - u, ((k & 2) ? r1 : r0) * step - v};
      }
      dst[u] = n ? guidedLabel(g, n, d[u], step) : a;
    }
  }
  return full;
}

}  // namespace rgbd

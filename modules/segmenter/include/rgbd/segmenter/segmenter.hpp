#pragma once
// Connected-components segmentation of a filtered cloud (report section 3.2):
// two points are joined when they are close, their normals agree and their
// CIE L*a*b* colours are near; components under a minimum size are dropped.
//  - fast (default): on the organized grid (4-neighbours), after removing
//    large planes (floor, walls, table tops), then merging adjacent components
//    whose shared boundary is continuous and not concave (a multi-coloured bag
//    split by colour, a box split at its convex edges: report 5.3).
//  - paper: the report's literal path on an unorganized cloud: k-d tree radius
//    neighbours (PCL), the three criteria, union-find; no plane removal.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "rgbd/cloud_codec.hpp"  // FilteredCloud
#include "rgbd/segmentation.hpp"

namespace CLI {
class App;
}

namespace rgbd {

struct SegmenterParams {
  bool paper_mode = false;
  // The report's three criteria (both modes).
  double distance_threshold = 0.015;   ///< metres between neighbours; fast mode scales it by max(1, z^2) (Kinect noise)
  double normal_dot_threshold = 0.985; ///< minimum dot product of the two unit normals (0.985 ~ 10 degrees)
  /// fast mode: metres beyond which the normals' angle tolerance grows in proportion to depth (the
  /// normal noise of a Kinect grows with z even over depth-adaptive windows); 0 = a fixed tolerance.
  double normal_reference_depth = 2.0;
  double lab_threshold = 40.0;         ///< maximum CIE76 Lab distance (Delta E) between neighbours
  int min_points = 100;                ///< cloud points; smaller components are dropped
  int max_points = 0;                  ///< cloud points; larger components are dropped (0 = no limit)
  // fast mode: plane removal
  bool remove_planes = true;
  double plane_min_area = 0.12;        ///< square metres; smaller planes are kept as objects (a box face)
  double plane_distance = 0.012;       ///< metres from the plane at 1 m depth (scaled by max(1, z^2))
  double plane_angle = 20.0;           ///< degrees between a point's normal and the plane's for an inlier
  int max_planes = 4;
  int plane_iterations = 200;          ///< RANSAC hypotheses per plane
  /// object faces (planes under plane_min_area) the search leaves out and looks past, at most; then
  /// it stops. A near chair back has more pixels than the desk top behind it (0 = stop at the first;
  /// 1 in the convexity set-up: with merge it cost the detector a frame on the unseen real split)
  int plane_face_skips = 0;
  /// metres from a removed plane at 1 m (x max(1, z)): an object's foot, the points this close to the
  /// plane that reach it through such points, goes with the plane. The smoothed normals there blend
  /// the object's side with the plane, so the angle test kept them (0 = off). The strip is a few
  /// pixels wide, so it grows with z, not with the noise's z^2: at 3.5 m z^2 would take a bag's
  /// whole body off the wall it leans on.
  double plane_foot_distance = 0.0;
  /// grid points: the foot strip's reach from the plane (1 = only the points touching it). A bag
  /// leaning on a wall at a shallow angle stays within the tolerance far up its back.
  int plane_foot_width = 2;
  // fast mode: merging adjacent components
  bool merge = true;
  int merge_min_edges = 6;             ///< grid edges of continuous boundary needed to merge two components
  double merge_min_continuity = 0.5;   ///< fraction of the shared boundary that is spatially continuous
  double merge_max_concave = 0.3;      ///< largest fraction of concave continuous edges (concave = separate objects)
  double merge_distance_factor = 1.0;  ///< boundary edges this many distance thresholds apart count as continuous
  double concavity_tolerance = 0.05;   ///< (n_p - n_q).(p - q)/|p - q| below -this is a concave edge
  // fast mode: convexity (LCCP's local convexity on the grid; replaces merge when on)
  bool convexity = false;
  double grid_concavity = 0.0;         ///< grid pass: neighbours with (n_p - n_q).(p - q)/|p - q| below -this stay apart (0 = off)
  int convex_patch = 6;                ///< grid points: side of the square tiles that cut components into patches
  int convex_patch_support = 0;        ///< grid points: a smaller patch adds its neighbours' normals (0 = off)
  double convex_tolerance = 10.0;      ///< degrees: a concave connection of patches with closer normals is kept
  bool convex_sanity = true;           ///< LCCP's sanity check: no convex join along the crease line
  int convex_min_edges = 1;            ///< continuous grid edges of joining connections two components need
  /// metres at 1 m (x max(1, z^2)): two near-parallel patches whose centres are further apart along
  /// their normals than this are a step (one object in front of another), not a smooth join
  double convex_step = 0.002;
  int convex_fragment = 30;            ///< cloud points: after joining, smaller components join their most-connected neighbour (0 = off)
  // paper mode
  double splat_size = 0.01;            ///< metres: footprint of one cloud point in the label image (the voxel leaf)

  std::string problem() const;
};

/// Adds the segmenter's options (names as the keys of config/segmenter.yaml).
void addSegmenterOptions(CLI::App& app, SegmenterParams& params, const std::string& prefix = "");
/// Reads a segmenter YAML file; throws std::runtime_error naming the file and the problem.
SegmenterParams loadSegmenterParams(const std::string& yaml_file);

/// A plane n.x + d = 0 with n toward the camera (d > 0 for planes in front of it).
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  float d = 0;
  int inliers = 0;
  float area = 0;  ///< square metres
  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
};

class Segmenter {
 public:
  /// Throws std::invalid_argument with problem() when the parameters are unusable.
  explicit Segmenter(const SegmenterParams& params);
  const SegmenterParams& params() const { return params_; }

  /// Segments one cloud. An empty cloud gives an empty segmentation; an
  /// unorganized cloud in fast mode is segmented by the paper path.
  Segmentation compute(const FilteredCloud& cloud);

  /// The planes removed from the last cloud (fast mode), largest first.
  const std::vector<Plane>& planes() const { return planes_; }

 private:
  Segmentation computeOrganized(const FilteredCloud& cloud);
  Segmentation computeUnorganized(const FilteredCloud& cloud);
  SegmenterParams params_;
  std::vector<Plane> planes_;
};

/// The label image on the full frame grid (CV_16UC1, frame_height x frame_width).
/// With the frame's `depth` (CV_16UC1, mm), a pixel takes the label of the
/// nearest of the four grid points around it whose depth matches its own
/// (within 4 mm, ~z^2 beyond 1 m), else of the one closest in depth, so a
/// silhouette falls where the depth jumps; where `depth` has no value the label
/// is 0. Without depth each grid label covers its step x step block.
cv::Mat fullResolutionLabels(const Segmentation& segmentation, const cv::Mat& depth = cv::Mat());

}  // namespace rgbd

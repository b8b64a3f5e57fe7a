#pragma once
// Turns one RGB-D frame into a filtered point cloud with colours and normals
// (report section 3.1). Two modes:
//  - fast (default): keeps the frame's grid (subsampled by grid_step), smooths
//    depth only across continuous surfaces, and estimates organized normals
//    from grid neighbours: a whole frame in about a millisecond.
//  - paper: the report's literal path, back-projection, PCL VoxelGrid and PCL
//    MovingLeastSquares (which also gives the normals); unorganized, ~1 s/frame.
#include <string>

#include "rgbd/cloud_codec.hpp"  // FilteredCloud, Cloud, CloudPoint
#include "rgbd/frame_codec.hpp"

namespace CLI {
class App;
}

namespace rgbd {

/// Defaults: those of config/cloud-filter.yaml (test/common/config_defaults_test.cpp holds them equal).
struct CloudFilterParams {
  bool paper_mode = false;
  double min_depth = 0.3;        ///< metres; nearer points are dropped (Kinect minimum range ~0.4 m)
  double max_depth = 8.0;        ///< metres; farther points are dropped (Kinect noise grows with z^2: depth_adaptive)
  // fast mode
  int grid_step = 2;             ///< frame pixels per cloud point; 1 = full resolution (8.6 MB message)
  int smooth_radius = 1;         ///< grid pixels of the depth smoothing window half-size; 0 = off
  double discontinuity = 0.03;   ///< depth jump, as a fraction of depth, that separates two surfaces
  int normal_radius = 2;         ///< grid pixels between the points whose difference spans a tangent
  /// Grow smooth_radius and normal_radius with depth beyond reference_depth_m:
  /// a point at z > reference uses round(radius * z / reference) (capped at 10
  /// and 20), so the windows stay about fixed in metres where Kinect noise
  /// (~z^2) would otherwise break far surfaces up. A grown smoothing window is
  /// sampled every radius/smooth_radius pixels (same cost). Off: fixed pixel windows.
  bool depth_adaptive = true;
  double reference_depth_m = 1.5;  ///< metres up to which the windows are unchanged
  // paper mode
  double voxel_leaf = 0.01;      ///< metres, VoxelGrid leaf size; 0 = no voxel filter
  double mls_radius = 0.03;      ///< metres, MovingLeastSquares search radius
  int mls_order = 2;             ///< MovingLeastSquares polynomial order (0 = plane fit only)

  /// "" when usable, else a one-line reason naming the bad parameter.
  std::string problem() const;
};

/// Adds the filter's options (names as the keys of config/cloud-filter.yaml)
/// to `app`; with `prefix` (e.g. "filter-") every name is prefixed.
void addCloudFilterOptions(CLI::App& app, CloudFilterParams& params, const std::string& prefix = "");

/// Reads a cloud-filter YAML file (the same keys as the options); throws
/// std::runtime_error naming the file and the key on an unknown key or bad value.
CloudFilterParams loadCloudFilterParams(const std::string& yaml_file);

class CloudFilter {
 public:
  /// Throws std::invalid_argument with problem() when the parameters are unusable.
  explicit CloudFilter(const CloudFilterParams& params);
  const CloudFilterParams& params() const { return params_; }

  /// Filters one frame. An empty frame, or a frame without a valid depth,
  /// gives an empty cloud (never throws on image content); throws
  /// std::invalid_argument when colour and depth sizes differ or the camera is unusable.
  FilteredCloud compute(const RgbdFrame& frame) const;
  /// The same into `out`; fast mode reuses the memory of `out.cloud` when no one
  /// else holds it (a node calls this once per frame: no 3.7 MB allocation each time).
  void compute(const RgbdFrame& frame, FilteredCloud& out) const;

 private:
  void computeFast(const RgbdFrame& frame, FilteredCloud& out) const;
  FilteredCloud computePaper(const RgbdFrame& frame) const;
  CloudFilterParams params_;
};

/// Fills normals of an organized cloud from grid neighbours `radius` apart,
/// skipping neighbours across a depth jump larger than `discontinuity` * z.
/// Normals point toward the camera; NaN where no tangent pair exists.
/// With reference_depth > 0 (metres) a point at z beyond it uses
/// round(radius * z / reference_depth) grid pixels (at most 20).
void computeOrganizedNormals(Cloud& cloud, int radius, double discontinuity, double reference_depth = 0);

}  // namespace rgbd

#pragma once
// One composite: a real backpack cut-out pasted into a real RGB-D frame, standing (or lying)
// on the frame's support plane, with a rounded depth shape, z-tested against the real depth,
// and Kinect-like depth (disparity quantisation, noise, dropout) and colour (gain, noise, soft
// edge) on the pasted pixels. Deterministic: the same inputs and seed give the same bytes.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "rgbd/composite/cutout.hpp"
#include "rgbd/composite/plane_fit.hpp"
#include "rgbd/frame_codec.hpp"

namespace rgbd::composite {

struct CompositeOptions {
  double min_distance_m = 0.8;      ///< depth of the contact point (metres); mOSD tables are ~1 m away
  double max_distance_m = 5.0;
  double min_height_m = 0.35;       ///< standing: physical height along the plane normal (metres)
  double max_height_m = 0.55;
  double lying_probability = 0.25;  ///< a lying pose: the cut-out turned on its side, lower and wider
  double lying_min_height_m = 0.20;
  double lying_max_height_m = 0.30;
  double min_thickness_m = 0.12;    ///< bulge towards the camera at the mask's centre (metres)
  double max_thickness_m = 0.25;
  double flip_probability = 0.5;    ///< horizontal mirror
  double min_visible_fraction = 0.4;  ///< of the cut-out's pixels, after the z-test and the image border
  int min_box_px = 12;              ///< both sides of the visible box at least this (pixels)
  double max_outside_fraction = 0.1;  ///< of the cut-out's pixels allowed outside the image
  int max_tries = 40;               ///< placements tried before giving up
  /// > 0: a placement that would enlarge the photo (BackpackCutout::resolution) more than this is refused (a 32-px photo
  /// looks like a bag only where a bag is that small: far away). 0 = no limit.
  double max_upscale = 0;
  double z_tolerance_m = 0.01;      ///< pasted shows where z < real + tolerance + 2 sigma(z) (contact rows)
  double min_gain = 0.6;            ///< colour gain range (towards the background's local brightness)
  double max_gain = 1.3;
  double min_color_sd = 2.0;        ///< colour noise std (8-bit levels)
  double max_color_sd = 4.0;
  double silhouette_dropout = 0.5;  ///< probability a pixel on the visible silhouette has no depth
  double random_dropout = 0.01;     ///< probability any other pasted pixel has no depth
};

/// What to draw: where and how. Sampled by compositeBackpack, or given (tests).
struct Pose {
  cv::Point contact_px;     ///< pixel of the contact point (on the plane)
  double height_m = 0.45;   ///< physical height along the plane normal (metres)
  double thickness_m = 0.18;
  bool lying = false;
  bool flip = false;
};

/// What was drawn.
struct Placement {
  std::string instance;
  Pose pose;
  Eigen::Vector3f contact{0, 0, 0};  ///< camera frame (metres)
  double distance_m = 0;             ///< depth (z) of the contact point (metres)
  double gain = 1;
  double color_sd = 0;
  double visible_fraction = 0;       ///< visible pixels / cut-out pixels at this scale
  cv::Rect box;                      ///< the visible pixels' bounding box: the label
  int tries = 0;                     ///< placements tried (compositeBackpack)
};

struct Composite {
  RgbdFrame frame;  ///< the background with the backpack pasted in
  Placement placement;
  cv::Mat visible;  ///< CV_8UC1 on the frame's grid, 255 = pasted pixel shown (the label's pixels)
  cv::Mat object_m; ///< CV_32FC1 ideal depth of the whole pasted object before the z-test (metres, 0 = none)
};

/// Draws cutout at pose on background; nothing, with a one-line *reason, when the placement
/// is refused (too small, too hidden, off the image, contact not on the plane's side).
std::optional<Composite> renderComposite(const RgbdFrame& background, const SupportPlane& plane,
                                         const BackpackCutout& cutout, const Pose& pose,
                                         const CompositeOptions& options, uint64_t seed, std::string* reason);

/// Samples poses (contact on a random plane pixel with depth in range, height, lying, flip)
/// until one is accepted, up to max_tries (a standing pose not accepted in half of them turns
/// lying); nothing, with *reason (the last refusal), otherwise.
std::optional<Composite> compositeBackpack(const RgbdFrame& background, const SupportPlane& plane,
                                           const BackpackCutout& cutout, const CompositeOptions& options,
                                           uint64_t seed, std::string* reason);

}  // namespace rgbd::composite

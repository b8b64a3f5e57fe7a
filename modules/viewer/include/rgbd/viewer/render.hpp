#pragma once
// Pictures of one frame for people: the colour image with segment and
// detection boxes, the label image in false colours, and a 3-D view of the
// segmented cloud from a virtual viewpoint (report Figures 1 and 3), all drawn
// in software with OpenCV so the viewer needs neither a GPU nor X.
// Every image here is CV_8UC3 in R,G,B order, like RgbdFrame::color; convert
// with toBgr() before cv::imwrite / cv::imshow.
#include <Eigen/Core>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "rgbd/frame_codec.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/drawing.hpp"
#include "rgbd/segmentation.hpp"
#include "rgbd/sequence_folder.hpp"

namespace rgbd::viewer {

/// The colour of segment `id` (RGB; rgbd/drawing.hpp): the same for an id in every frame and
/// every view, black for 0, never close to red (red marks the best detection).
using rgbd::segmentColor;


/// How the colour-image overlay is drawn. Colours are RGB.
struct OverlayOptions {
  int segment_thickness = 1;                     ///< pixels; segment boxes, in segmentColor(id)
  int best_thickness = 3;                        ///< pixels; the best detection's box
  int hypothesis_thickness = 1;                  ///< pixels; the other detections' boxes
  cv::Vec3b best_color{255, 0, 0};               ///< red, like the 3-D view's sphere
  cv::Vec3b hypothesis_color{255, 255, 255};
  cv::Vec3b truth_color{0, 255, 0};              ///< ground-truth boxes, dashed
  bool show_segments = true;
  bool show_hypotheses = true;
  double font_scale = 0.5;
};

/// The frame's colour image with every segment's box (in its colour), the other
/// hypotheses thin and dotted (a segment's box shows between the dots when they
/// coincide), the best detection thick with "method score", and the labelled
/// ground-truth boxes dashed with their label below. Drawn in that order.
cv::Mat renderOverlay(const RgbdFrame& frame, const Segmentation* segmentation, const DetectionList* detections,
                      const std::vector<BoxLabel>& truth = {}, const OverlayOptions& options = {});

/// The label image in false colours (segmentColor, 0 = black), scaled back by
/// label_step to `size` (the frame's size) with nearest-neighbour so ids stay exact.
/// An empty label image gives a black picture.
cv::Mat renderLabels(const Segmentation& segmentation, cv::Size size);

/// Where the 3-D view's virtual camera sits: it orbits `target` (default: the
/// point on the optical axis at the median depth of the frame) at `distance`, turned
/// by `yaw_deg` about the vertical and raised by `pitch_deg`, and looks at the target.
/// yaw = pitch = 0 with the default target and distance is the real camera
/// when the target lies on its optical axis.
struct CloudViewOptions {
  double yaw_deg = 30.0;        ///< degrees about the vertical; positive moves the viewpoint to the right
  double pitch_deg = 20.0;      ///< degrees of elevation; positive raises the viewpoint and looks down
  double distance = 0.0;        ///< metres from the viewpoint to the target; 0 = the target's distance from the real camera
  Eigen::Vector3f target = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());  ///< metres, camera frame; NaN = automatic
  int width = 0;                ///< output pixels; 0 = the frame's width
  int height = 0;               ///< output pixels; 0 = the frame's height
  double focal = 0.0;           ///< virtual focal length, pixels; 0 = the frame camera's fx scaled to width
  int point_step = 2;           ///< back-project every Nth pixel in both directions (1 = all)
  int max_splat = 6;            ///< pixels; upper bound of a point's square splat side
  double splat_scale = 1.5;     ///< splat side / on-screen gap between neighbours (> 1 closes slanted surfaces)
  double normal_shading = 0.5;  ///< 0..1; Lambert shading by the depth image's normals, lit from the viewpoint (0 = flat)
  bool show_unsegmented = true; ///< draw points with label 0 in grey
  cv::Vec3b unsegmented_color{128, 128, 128};
  cv::Vec3b background{24, 24, 32};
  double depth_shading = 0.4;   ///< 0..1; far points darkened by up to this fraction, a depth cue
  double sphere_radius = 0.08;  ///< metres; the best detection's marker
  cv::Vec3b sphere_color{255, 0, 0};
  double min_depth = 0.1, max_depth = 10.0;  ///< metres; depths outside are ignored
};

/// The virtual camera of a view: a point p (metres, camera frame) maps to
/// p_v = rotation * (p - position), then pixel = (focal*x/z + cx, focal*y/z + cy).
struct VirtualCamera {
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  double focal = 525.0, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;
  /// False when p is behind the virtual camera.
  bool project(const Eigen::Vector3f& p, double& u, double& v, double& z) const;
};

/// The virtual camera `options` describe for `frame` (the automatic target needs the depth image).
VirtualCamera makeVirtualCamera(const RgbdFrame& frame, const CloudViewOptions& options);

/// Where the best detection's marker goes: its centroid, else its segment's
/// centroid, else the box centre back-projected at the median depth in the box;
/// NaN when there is no best detection or none of these is known.
Eigen::Vector3f markerPosition(const RgbdFrame& frame, const Segmentation* segmentation,
                               const DetectionList* detections);

/// The segmented cloud (each point in its segment's colour, grey when
/// unsegmented) seen from the virtual camera: z-buffered square splats sized
/// to close the gaps between neighbouring points, and the best detection as a
/// shaded red sphere drawn on top so it is never hidden inside its segment.
cv::Mat renderCloudView(const RgbdFrame& frame, const Segmentation* segmentation, const DetectionList* detections,
                        const CloudViewOptions& options = {});

/// Which views a panel holds, left to right.
struct PanelOptions {
  bool overlay = true;
  bool labels = true;
  bool cloud = true;
  bool caption = true;  ///< a strip on top: seq, segment count, best detection
  OverlayOptions overlay_options;
  CloudViewOptions cloud_options;
};

/// The chosen views side by side, each scaled to the frame's height.
cv::Mat renderPanel(const RgbdFrame& frame, const Segmentation* segmentation, const DetectionList* detections,
                    const std::vector<BoxLabel>& truth = {}, const PanelOptions& options = {});

/// RGB -> BGR for cv::imwrite and cv::imshow.
cv::Mat toBgr(const cv::Mat& rgb);

}  // namespace rgbd::viewer

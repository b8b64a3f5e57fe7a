#include "rgbd/composite/paste.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "rgbd/composite/random.hpp"
#include "rgbd/synth/kinect_noise.hpp"

namespace rgbd::composite {
namespace {

/// The cut-out scaled, turned and placed on the frame's grid, clipped to `roi`.
struct Sprite {
  cv::Rect roi;      ///< on the frame's grid
  cv::Mat rgb;       ///< CV_8UC3, roi-sized
  cv::Mat soft;      ///< CV_8UC1 interpolated mask, roi-sized
  cv::Mat hard;      ///< CV_8UC1 soft >= 128
  int total_px = 0;  ///< cut-out pixels at this scale, inside the image or not
};

Eigen::Vector3f ray(const CameraModel& c, double u, double v) {
  return {static_cast<float>((u - c.cx) / c.fx), static_cast<float>((v - c.cy) / c.fy), 1.0f};
}

/// Resizes the oriented cut-out to h_px tall and maps its bottom centre to `bottom`, its up to
/// the image direction of the plane normal `up` (unit, image coordinates).
bool placeSprite(const BackpackCutout& cut, const Pose& pose, const cv::Point2d& bottom, const cv::Point2d& up,
                 double h_px, cv::Size image, Sprite& s) {
  cv::Mat rgb = cut.rgb, mask = cut.mask;
  if (pose.lying) {  // on its side: what was its height is now its width
    cv::rotate(rgb, rgb, cv::ROTATE_90_CLOCKWISE);
    cv::rotate(mask, mask, cv::ROTATE_90_CLOCKWISE);
  }
  if (pose.flip) {
    cv::flip(rgb, rgb, 1);
    cv::flip(mask, mask, 1);
  }
  const double scale = h_px / mask.rows;
  const cv::Size size(std::max(1, static_cast<int>(std::lround(mask.cols * scale))),
                      std::max(1, static_cast<int>(std::lround(h_px))));
  const int interp = scale < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR;
  cv::Mat rgb_s, mask_s;
  cv::resize(rgb, rgb_s, size, 0, 0, interp);
  cv::resize(mask, mask_s, size, 0, 0, interp);
  s.total_px = cv::countNonZero(mask_s >= 128);
  if (s.total_px == 0) return false;
  // x_img = R (x - b) + bottom, R turning the sprite's up (0, -1) into `up`.
  const double sn = up.x, cs = -up.y;
  const cv::Point2d b(size.width / 2.0, size.height);
  cv::Matx23d m(cs, -sn, 0, sn, cs, 0);
  m(0, 2) = bottom.x - (cs * b.x - sn * b.y);
  m(1, 2) = bottom.y - (sn * b.x + cs * b.y);
  std::vector<cv::Point2f> corners{{0, 0}, {float(size.width), 0}, {0, float(size.height)},
                                   {float(size.width), float(size.height)}};
  cv::transform(corners, corners, m);
  s.roi = cv::boundingRect(corners) & cv::Rect(cv::Point(0, 0), image);
  if (s.roi.area() == 0) return false;
  m(0, 2) -= s.roi.x;
  m(1, 2) -= s.roi.y;
  cv::warpAffine(rgb_s, s.rgb, m, s.roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::warpAffine(mask_s, s.soft, m, s.roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  s.hard = s.soft >= 128;
  return true;
}

/// Ideal depth (metres) of the rounded object on the sprite's pixels: the ray through each pixel
/// meets a billboard through the contact point p that contains the plane normal and faces the
/// camera, offset towards the camera by thickness * sqrt(distance to the silhouette / its maximum),
/// the offset capped by the height above the support so that the object rests on it, and every
/// point kept between the support and the object's height.
cv::Mat objectDepth(const Sprite& s, const CameraModel& cam, const SupportPlane& plane, const Eigen::Vector3f& p,
                    double height, double thickness) {
  const float top = static_cast<float>(height);
  cv::Mat dt;
  cv::distanceTransform(s.hard, dt, cv::DIST_L2, 3);
  double dt_max = 0;
  cv::minMaxLoc(dt, nullptr, &dt_max);
  const Eigen::Vector3f& n = plane.normal;
  const Eigen::Vector3f pn = p.normalized();
  Eigen::Vector3f m = -(pn - pn.dot(n) * n);  // horizontal, towards the camera
  m = m.norm() > 1e-3f ? m.normalized() : Eigen::Vector3f(-pn);
  const float mp = m.dot(p);
  cv::Mat z(s.roi.size(), CV_32FC1, cv::Scalar(0));
  for (int y = 0; y < s.roi.height; ++y)
    for (int x = 0; x < s.roi.width; ++x) {
      if (!s.hard.at<uint8_t>(y, x)) continue;
      const Eigen::Vector3f r = ray(cam, s.roi.x + x + 0.0, s.roi.y + y + 0.0);
      const float mr = m.dot(r), nr = n.dot(r);
      if (!(mr < -1e-6f) || !(nr < -1e-6f)) continue;
      const float tb = mp / mr;  // on the billboard
      const float base_height = std::max(0.0f, plane.height(r * tb));
      const float prof = std::sqrt(std::min(1.0f, dt.at<float>(y, x) / static_cast<float>(std::max(1.0, dt_max))));
      const float offset = std::min(static_cast<float>(thickness) * prof, base_height);
      // Nearer along the ray is higher: no higher than the object's height (camera looking down).
      const float t = std::max((offset + mp) / mr, (top - plane.offset) / nr);
      if (t > 0.05f) z.at<float>(y, x) = t;  // r.z == 1: t is the depth
    }
  return z;
}

/// Visible = object pixel nearer than the real surface (or the real depth is missing).
cv::Mat zTest(const cv::Mat& object_roi, const cv::Mat& real_mm, const CompositeOptions& o) {
  synth::KinectNoiseSpec spec;
  cv::Mat vis(object_roi.size(), CV_8UC1, cv::Scalar(0));
  for (int y = 0; y < object_roi.rows; ++y)
    for (int x = 0; x < object_roi.cols; ++x) {
      const float z = object_roi.at<float>(y, x);
      if (z <= 0) continue;
      const double zr = real_mm.at<uint16_t>(y, x) * 0.001;
      if (zr <= 0 || z < zr + o.z_tolerance_m + 2.0 * spec.sigmaAt(zr)) vis.at<uint8_t>(y, x) = 255;
    }
  return vis;
}

/// Kinect depth of the shown pixels written into depth_roi (millimetres): disparity noise and
/// 1/8-px quantisation (rgbd_synth's model with this camera's focal length), then no depth on
/// part of the silhouette and on a few random pixels.
void kinectDepth(const cv::Mat& object_roi, const cv::Mat& vis, double fx, const CompositeOptions& o, Rng& rng,
                 cv::Mat depth_roi) {
  synth::KinectNoiseSpec spec;
  spec.ir_focal_px = fx;
  spec.misregistration_dx = spec.misregistration_dy = 0;
  spec.projector_shadow = false;
  cv::Mat ideal(object_roi.size(), CV_32FC1, cv::Scalar(0));
  object_roi.copyTo(ideal, vis);
  const cv::Mat mm = synth::KinectNoiseModel(spec).applyDepth(ideal, rng.next());
  cv::Mat inner;
  cv::erode(vis, inner, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  for (int y = 0; y < vis.rows; ++y)
    for (int x = 0; x < vis.cols; ++x) {
      if (!vis.at<uint8_t>(y, x)) continue;
      const double p = inner.at<uint8_t>(y, x) ? o.random_dropout : o.silhouette_dropout;
      depth_roi.at<uint16_t>(y, x) = rng.chance(p) ? 0 : mm.at<uint16_t>(y, x);
    }
}

double meanLuma(const cv::Mat& rgb, const cv::Mat& mask) {
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  return cv::mean(gray, mask)[0];
}

/// The cut-out's colour (gain towards the background's local brightness, Kinect-like noise and
/// softness), blended over the shown pixels with a 1-px feathered edge.
void pasteColor(const Sprite& s, const cv::Mat& vis, const CompositeOptions& o, Rng& rng, cv::Mat& color,
                Placement& pl) {
  const cv::Rect around = cv::Rect(s.roi.x - s.roi.width / 2, s.roi.y - s.roi.height / 2, s.roi.width * 2,
                                   s.roi.height * 2) & cv::Rect(0, 0, color.cols, color.rows);
  cv::Mat outside(around.size(), CV_8UC1, cv::Scalar(255));
  outside(s.roi - around.tl()).setTo(0, s.hard);
  const double bg = meanLuma(color(around), outside), fg = std::max(1.0, meanLuma(s.rgb, s.hard));
  // Half a uniform draw, half the brightness ratio (both in the gain range): dark bags on a bright
  // table get brighter, but not all by the same gain.
  const double ratio = std::clamp(std::max(bg, 1.0) / fg, o.min_gain, o.max_gain);
  pl.gain = 0.5 * rng.uniform(o.min_gain, o.max_gain) + 0.5 * ratio;
  pl.color_sd = rng.uniform(o.min_color_sd, o.max_color_sd);
  cv::Mat patch = color(s.roi).clone();  // outside the mask: the background, so the blur mixes with it
  cv::Mat gained;
  s.rgb.convertTo(gained, CV_8UC3, pl.gain);
  gained.copyTo(patch, s.hard);
  synth::KinectNoiseSpec spec;
  spec.color_sigma = pl.color_sd;
  synth::KinectNoiseModel(spec).applyColor(patch, rng.next());
  cv::Mat alpha;
  cv::GaussianBlur(vis, alpha, cv::Size(3, 3), 0.8);
  cv::Mat dst = color(s.roi);
  for (int y = 0; y < vis.rows; ++y)
    for (int x = 0; x < vis.cols; ++x) {
      if (!vis.at<uint8_t>(y, x)) continue;
      const float a = std::min(alpha.at<uint8_t>(y, x), s.soft.at<uint8_t>(y, x)) / 255.0f;
      cv::Vec3b& d = dst.at<cv::Vec3b>(y, x);
      const cv::Vec3b& f = patch.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) d[c] = cv::saturate_cast<uint8_t>(a * f[c] + (1.0f - a) * d[c]);
    }
}

}  // namespace

std::optional<Composite> renderComposite(const RgbdFrame& bg, const SupportPlane& plane, const BackpackCutout& cut,
                                         const Pose& pose, const CompositeOptions& o, uint64_t seed,
                                         std::string* reason) {
  auto refuse = [&](const std::string& why) -> std::optional<Composite> {
    if (reason) *reason = why;
    return std::nullopt;
  };
  const CameraModel& cam = bg.camera;
  if (bg.depth.type() != CV_16UC1 || bg.color.type() != CV_8UC3 || bg.depth.size() != bg.color.size())
    return refuse("background is not CV_8UC3 colour with CV_16UC1 depth of one size");
  if (cut.mask.empty() || cut.rgb.size() != cut.mask.size()) return refuse("empty cut-out");
  const Eigen::Vector3f r = ray(cam, pose.contact_px.x, pose.contact_px.y);
  const float nr = plane.normal.dot(r);
  if (!(nr < -1e-6f) || plane.offset <= 0) return refuse("the contact ray does not meet the plane from above");
  const Eigen::Vector3f p = r * (-plane.offset / nr);
  const Eigen::Vector3f top = p + static_cast<float>(pose.height_m) * plane.normal;
  double ub, vb, ut, vt;
  if (!cam.project(p, ub, vb) || !cam.project(top, ut, vt)) return refuse("the object is behind the camera");
  const double h_px = std::hypot(ut - ub, vt - vb);
  if (h_px < o.min_box_px) return refuse("too small (" + std::to_string(h_px) + " px tall)");
  const double upscale = h_px * cut.resolution / (pose.lying ? cut.mask.cols : cut.mask.rows);
  if (o.max_upscale > 0 && upscale > o.max_upscale)
    return refuse("the cut-out would be upscaled " + std::to_string(upscale) + "x");
  Sprite s;
  const cv::Point2d up((ut - ub) / h_px, (vt - vb) / h_px);
  if (!placeSprite(cut, pose, {ub, vb}, up, h_px, bg.color.size(), s)) return refuse("off the image");
  const int inside = cv::countNonZero(s.hard);
  if (inside < (1.0 - o.max_outside_fraction) * s.total_px) return refuse("leaves the image");

  const cv::Mat object_roi = objectDepth(s, cam, plane, p, pose.height_m, pose.thickness_m);
  const cv::Mat vis = zTest(object_roi, bg.depth(s.roi), o);
  const int shown = cv::countNonZero(vis);
  // The warp's interpolation can add a few mask pixels to the resized count: at most 1.
  const double fraction = std::min(1.0, static_cast<double>(shown) / s.total_px);
  if (fraction < o.min_visible_fraction) return refuse("hidden (" + std::to_string(fraction) + " visible)");
  const cv::Rect box = cv::boundingRect(vis) + s.roi.tl();
  if (box.width < o.min_box_px || box.height < o.min_box_px) return refuse("visible box too small");

  Composite out;
  out.frame = bg;
  out.frame.color = bg.color.clone();
  out.frame.depth = bg.depth.clone();
  Rng rng(seed);
  Placement& pl = out.placement;
  pl.instance = cut.name;
  pl.pose = pose;
  pl.contact = p;
  pl.distance_m = p.z();
  pl.visible_fraction = fraction;
  pl.box = box;
  pasteColor(s, vis, o, rng, out.frame.color, pl);
  kinectDepth(object_roi, vis, cam.fx, o, rng, out.frame.depth(s.roi));
  out.visible = cv::Mat::zeros(bg.depth.size(), CV_8UC1);
  vis.copyTo(out.visible(s.roi));
  out.object_m = cv::Mat::zeros(bg.depth.size(), CV_32FC1);
  object_roi.copyTo(out.object_m(s.roi));
  return out;
}

std::optional<Composite> compositeBackpack(const RgbdFrame& bg, const SupportPlane& plane, const BackpackCutout& cut,
                                           const CompositeOptions& o, uint64_t seed, std::string* reason) {
  // Contact candidates, nearest first: a depth is drawn uniformly, then a pixel near it in the
  // list, so far placements are as common as near ones although the near plane has more pixels.
  std::vector<std::pair<uint16_t, cv::Point>> cand;
  for (int v = 0; v < plane.inliers.rows; ++v)
    for (int u = 0; u < plane.inliers.cols; ++u) {
      const uint16_t mm = bg.depth.at<uint16_t>(v, u);
      if (plane.inliers.at<uint8_t>(v, u) && mm >= o.min_distance_m * 1000 && mm <= o.max_distance_m * 1000)
        cand.push_back({mm, {u, v}});
    }
  if (cand.empty()) {
    if (reason) *reason = "no plane pixel between " + std::to_string(o.min_distance_m) + " and " +
                          std::to_string(o.max_distance_m) + " m";
    return std::nullopt;
  }
  std::stable_sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Rng rng(seed);
  std::string why;
  // Drawn once, not per try: refusals (a standing bag leaves the image more often) must not
  // change the mix of poses.
  Pose pose;
  pose.lying = rng.chance(o.lying_probability);
  pose.flip = rng.chance(o.flip_probability);
  for (int t = 1; t <= o.max_tries; ++t) {
    // A standing bag that fits nowhere (a table seen from under 1 m): lying, lower, for the rest.
    if (t == o.max_tries / 2 + 1) pose.lying = true;
    const double z = rng.uniform(cand.front().first, cand.back().first);
    auto it = std::lower_bound(cand.begin(), cand.end(), z, [](const auto& c, double v) { return c.first < v; });
    const int at = static_cast<int>(it - cand.begin());
    const int span = std::max(1, static_cast<int>(cand.size()) / 50);
    const int i = std::clamp(at - span + rng.index(2 * span + 1), 0, static_cast<int>(cand.size()) - 1);
    pose.contact_px = cand[static_cast<size_t>(i)].second;
    pose.height_m = pose.lying ? rng.uniform(o.lying_min_height_m, o.lying_max_height_m)
                               : rng.uniform(o.min_height_m, o.max_height_m);
    pose.thickness_m = rng.uniform(o.min_thickness_m, o.max_thickness_m);
    auto c = renderComposite(bg, plane, cut, pose, o, rng.next(), &why);
    if (c) {
      c->placement.tries = t;
      return c;
    }
  }
  if (reason) *reason = "no placement accepted in " + std::to_string(o.max_tries) + " tries (last: " + why + ")";
  return std::nullopt;
}

}  // namespace rgbd::composite

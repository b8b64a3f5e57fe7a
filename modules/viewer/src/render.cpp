#include "rgbd/viewer/render.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace rgbd::viewer {
namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Scalar scalar(const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); }

// Segment colours are asked for per point: cache them per id.
class Palette {
 public:
  const cv::Vec3b& operator()(int id) {
    auto it = cache_.find(id);
    if (it == cache_.end()) it = cache_.emplace(id, segmentColor(id)).first;
    return it->second;
  }

 private:
  std::unordered_map<int, cv::Vec3b> cache_;
};

bool usableLabels(const Segmentation* s) {
  return s != nullptr && !s->labels.empty() && s->labels.type() == CV_16UC1 && s->label_step >= 1;
}

// The label of full-frame pixel (u, v): the label grid is the frame grid subsampled by label_step.
int labelAt(const Segmentation& s, int u, int v) {
  const int r = std::min(v / s.label_step, s.labels.rows - 1);
  const int c = std::min(u / s.label_step, s.labels.cols - 1);
  return s.labels.at<uint16_t>(r, c);
}

cv::Size frameSize(const RgbdFrame& frame) {
  if (!frame.color.empty()) return frame.color.size();
  if (!frame.depth.empty()) return frame.depth.size();
  return {frame.camera.width, frame.camera.height};
}

void dashedRectangle(cv::Mat& img, const cv::Rect& r, const cv::Scalar& color, int thickness, double kDash,
                     double kGap) {
  const cv::Point corners[4] = {r.tl(), {r.x + r.width - 1, r.y}, {r.x + r.width - 1, r.y + r.height - 1},
                                {r.x, r.y + r.height - 1}};
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = corners[i], b = corners[(i + 1) % 4];
    const double len = cv::norm(b - a);
    if (len < 1.0) continue;
    const cv::Point2d dir = (b - a) / len;
    for (double t = 0; t < len; t += kDash + kGap) {
      const cv::Point2d p = a + dir * t, q = a + dir * std::min(len, t + kDash);
      cv::line(img, cv::Point(cvRound(p.x), cvRound(p.y)), cv::Point(cvRound(q.x), cvRound(q.y)), color, thickness);
    }
  }
}

// Text on a filled strip just above the box (inside it when there is no room above).
void boxCaption(cv::Mat& img, const cv::Rect& box, const std::string& text, const cv::Vec3b& bg, double scale) {
  int baseline = 0;
  const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  const int h = ts.height + baseline + 4;
  int y = box.y - h;
  if (y < 0) y = box.y;
  // Kept inside the picture when the box touches its right edge.
  const cv::Rect strip(std::max(0, std::min(box.x, img.cols - ts.width - 4)), y, ts.width + 4, h);
  cv::rectangle(img, strip, scalar(bg), cv::FILLED);
  // Dark text on light colours, light text on dark ones.
  const double luma = 0.299 * bg[0] + 0.587 * bg[1] + 0.114 * bg[2];
  const cv::Scalar fg = luma > 128 ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255);
  cv::putText(img, text, {strip.x + 2, strip.y + ts.height + 2}, cv::FONT_HERSHEY_SIMPLEX, scale, fg, 1, cv::LINE_AA);
}

std::string scoreText(const Detection& d) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s %.2f", methodName(d.method).c_str(), d.score);
  return buf;
}

float medianDepthMetres(const cv::Mat& depth, const cv::Rect& roi, double min_m, double max_m, int step) {
  std::vector<uint16_t> v;
  const cv::Rect r = roi & cv::Rect(0, 0, depth.cols, depth.rows);
  for (int y = r.y; y < r.y + r.height; y += step)
    for (int x = r.x; x < r.x + r.width; x += step) {
      const uint16_t d = depth.at<uint16_t>(y, x);
      if (d >= min_m * 1000.0 && d <= max_m * 1000.0 && d > 0) v.push_back(d);
    }
  if (v.empty()) return std::numeric_limits<float>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2] / 1000.0f;
}

// The surface tangent at pixel (c, r) along (dc, dr): central difference when
// both neighbours lie on the same surface as the pixel (depth within 2% per 4
// pixels), else the one-sided difference that does; false at an isolated point.
bool tangent(const RgbdFrame& f, int c, int r, int dc, int dr, Eigen::Vector3f& t) {
  const float z = f.depth.at<uint16_t>(r, c);
  auto sample = [&](int s, Eigen::Vector3f& p) {
    const int cc = c + s * dc, rr = r + s * dr;
    if (cc < 0 || rr < 0 || cc >= f.depth.cols || rr >= f.depth.rows) return false;
    const float zz = f.depth.at<uint16_t>(rr, cc);
    if (zz == 0 || std::fabs(zz - z) > 0.005f * (dc + dr) * z) return false;
    p = f.camera.backProject(cc, rr, zz / 1000.0);
    return true;
  };
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
  const bool has_lo = sample(-1, lo), has_hi = sample(1, hi);
  const Eigen::Vector3f mid = f.camera.backProject(c, r, z / 1000.0);
  if (has_lo && has_hi) t = hi - lo;
  else if (has_hi) t = hi - mid;
  else if (has_lo) t = mid - lo;
  else return false;
  return true;
}

const Detection* bestDetection(const DetectionList* detections) {
  if (detections == nullptr || detections->best < 0 ||
      detections->best >= static_cast<int>(detections->detections.size()))
    return nullptr;
  return &detections->detections[detections->best];
}

cv::Mat fitHeight(const cv::Mat& img, int height) {
  if (img.rows == height) return img;
  cv::Mat out;
  cv::resize(img, out, cv::Size(std::max(1, cvRound(img.cols * double(height) / img.rows)), height), 0, 0,
             cv::INTER_AREA);
  return out;
}

}  // namespace

cv::Mat renderOverlay(const RgbdFrame& frame, const Segmentation* segmentation, const DetectionList* detections,
                      const std::vector<BoxLabel>& truth, const OverlayOptions& options) {
  cv::Mat img;
  if (!frame.color.empty() && frame.color.type() == CV_8UC3)
    img = frame.color.clone();
  else
    img = cv::Mat(frameSize(frame), CV_8UC3, cv::Scalar::all(0));
  if (segmentation != nullptr && options.show_segments)
    for (const Segment& s : segmentation->segments)
      if (s.bbox.area() > 0) cv::rectangle(img, s.bbox, scalar(segmentColor(s.id)), options.segment_thickness);
  const Detection* best = bestDetection(detections);
  if (detections != nullptr && options.show_hypotheses)
    for (const Detection& d : detections->detections)
      if (&d != best && d.box.area() > 0)
        // Dotted: a hypothesis often has its segment's box, whose colour then shows between the dots.
        dashedRectangle(img, d.box, scalar(options.hypothesis_color), options.hypothesis_thickness, 3.0, 3.0);
  if (best != nullptr && best->box.area() > 0) {
    cv::rectangle(img, best->box, scalar(options.best_color), options.best_thickness);
    boxCaption(img, best->box, scoreText(*best), options.best_color, options.font_scale);
  }
  for (const BoxLabel& t : truth) {
    if (t.box.area() <= 0) continue;
    dashedRectangle(img, t.box, scalar(options.truth_color), 2, 8.0, 4.0);
    // Truth captions go below the box so they do not cover the detection's.
    const cv::Rect below(t.box.x, t.box.y + t.box.height + 20, t.box.width, 0);
    if (!t.label.empty()) boxCaption(img, below, t.label, options.truth_color, options.font_scale);
  }
  return img;
}

cv::Mat renderLabels(const Segmentation& segmentation, cv::Size size) {
  cv::Mat img(size, CV_8UC3, cv::Scalar::all(0));
  if (!usableLabels(&segmentation)) return img;
  Palette palette;
  int last_id = 0;
  cv::Vec3b last_color(0, 0, 0);
  for (int v = 0; v < size.height; ++v) {
    auto* row = img.ptr<cv::Vec3b>(v);
    for (int u = 0; u < size.width; ++u) {
      const int id = labelAt(segmentation, u, v);
      if (id != last_id) {  // runs of one id are the rule: look the colour up once per run
        last_id = id;
        last_color = palette(id);
      }
      row[u] = last_color;
    }
  }
  return img;
}

bool VirtualCamera::project(const Eigen::Vector3f& p, double& u, double& v, double& z) const {
  const Eigen::Vector3f q = rotation * (p - position);
  if (!(q.z() > 1e-6f) || !q.allFinite()) return false;
  z = q.z();
  u = focal * q.x() / q.z() + cx;
  v = focal * q.y() / q.z() + cy;
  return true;
}

VirtualCamera makeVirtualCamera(const RgbdFrame& frame, const CloudViewOptions& o) {
  VirtualCamera cam;
  const cv::Size fs = frameSize(frame);
  cam.width = o.width > 0 ? o.width : fs.width;
  cam.height = o.height > 0 ? o.height : fs.height;
  // Default intrinsics are the real camera's, scaled to the output size.
  const double sx = double(cam.width) / std::max(1, fs.width), sy = double(cam.height) / std::max(1, fs.height);
  cam.focal = o.focal > 0 ? o.focal : frame.camera.fx * sx;
  cam.cx = frame.camera.cx * sx;
  cam.cy = frame.camera.cy * sy;

  Eigen::Vector3f target = o.target;
  if (!target.allFinite()) {
    float z = frame.depth.empty() ? std::numeric_limits<float>::quiet_NaN()
                                  : medianDepthMetres(frame.depth, cv::Rect(0, 0, frame.depth.cols, frame.depth.rows),
                                                      o.min_depth, o.max_depth, 4);
    if (!std::isfinite(z)) z = 2.0f;  // nothing to look at: any sane distance
    target = Eigen::Vector3f(0, 0, z);
  }
  const double d = o.distance > 0 ? o.distance : std::max(0.1, double(target.norm()));
  // Straight overhead has no defined "right": stop just short of it.
  const double yaw = o.yaw_deg * kPi / 180.0, pitch = std::clamp(o.pitch_deg, -89.0, 89.0) * kPi / 180.0;
  // Optical frame: y points down, so raising the viewpoint is -y.
  const Eigen::Vector3f offset(float(d * std::sin(yaw) * std::cos(pitch)), float(-d * std::sin(pitch)),
                               float(-d * std::cos(yaw) * std::cos(pitch)));
  cam.position = target + offset;
  const Eigen::Vector3f forward = (-offset).normalized();
  const Eigen::Vector3f right = Eigen::Vector3f(Eigen::Vector3f::UnitY()).cross(forward).normalized();
  const Eigen::Vector3f down = forward.cross(right);
  cam.rotation.row(0) = right.transpose();
  cam.rotation.row(1) = down.transpose();
  cam.rotation.row(2) = forward.transpose();
  return cam;
}

Eigen::Vector3f markerPosition(const RgbdFrame& frame, const Segmentation* segmentation,
                               const DetectionList* detections) {
  const Eigen::Vector3f none = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const Detection* best = bestDetection(detections);
  if (best == nullptr) return none;
  if (best->centroid.allFinite()) return best->centroid;
  if (segmentation != nullptr)
    for (const Segment& s : segmentation->segments)
      if (s.id == best->segment_id && s.num_points > 0 && s.centroid.allFinite()) return s.centroid;
  if (frame.depth.empty() || best->box.area() <= 0) return none;
  const float z = medianDepthMetres(frame.depth, best->box, 0.1, 10.0, 2);
  if (!std::isfinite(z)) return none;
  const cv::Point2f c = best->center();
  return frame.camera.backProject(c.x, c.y, z);
}

namespace {

struct Splat {  ///< one back-projected depth pixel, drawn as a square
  float u, v, z;
  int size;
  cv::Vec3b color;
};

// First pass: every step-th depth pixel in range (and segmented, unless show_unsegmented),
// seen from the virtual camera, coloured by its segment and lit by its normal.
std::vector<Splat> cloudSplats(const RgbdFrame& frame, const Segmentation* segmentation, const VirtualCamera& cam,
                               const CloudViewOptions& o) {
  const bool labelled = usableLabels(segmentation);
  const int step = std::max(1, o.point_step);
  std::vector<Splat> splats;
  if (!frame.depth.empty() && frame.depth.type() == CV_16UC1) {
    splats.reserve(size_t(frame.depth.rows / step + 1) * size_t(frame.depth.cols / step + 1));
    Palette palette;
    const uint16_t lo = cv::saturate_cast<uint16_t>(o.min_depth * 1000.0);
    const uint16_t hi = cv::saturate_cast<uint16_t>(o.max_depth * 1000.0);
    for (int r = 0; r < frame.depth.rows; r += step) {
      const auto* drow = frame.depth.ptr<uint16_t>(r);
      for (int c = 0; c < frame.depth.cols; c += step) {
        const uint16_t dmm = drow[c];
        if (dmm == 0 || dmm < lo || dmm > hi) continue;
        const int id = labelled ? labelAt(*segmentation, c, r) : 0;
        if (id == 0 && !o.show_unsegmented) continue;
        const float z = dmm / 1000.0f;
        const Eigen::Vector3f p = frame.camera.backProject(c, r, z);
        double u, v, zv;
        if (!cam.project(p, u, v, zv)) continue;
        // A splat as wide as the gap to the next back-projected point, seen from
        // here, widened for surfaces seen at a slant.
        const double gap_m = z * step / frame.camera.fx;
        const int size =
            std::clamp(int(std::ceil(o.splat_scale * cam.focal * gap_m / zv)), 1, std::max(1, o.max_splat));
        float light = 1.0f;
        if (o.normal_shading > 0) {
          const int k = std::max(step, 4);  // Kinect depth steps make 1-pixel normals noisy
          Eigen::Vector3f dx, dy;
          if (tangent(frame, c, r, k, 0, dx) && tangent(frame, c, r, 0, k, dy)) {
            const Eigen::Vector3f n = dx.cross(dy).normalized();
            const Eigen::Vector3f to_eye = (cam.position - p).normalized();
            light = float(1.0 - o.normal_shading + o.normal_shading * std::fabs(n.dot(to_eye)));
          } else {
            light = float(1.0 - 0.5 * o.normal_shading);  // no surface around it: a middle light
          }
        }
        const cv::Vec3b& base = id ? palette(id) : o.unsegmented_color;
        splats.push_back({float(u), float(v), float(zv), size,
                          cv::Vec3b(cv::saturate_cast<uchar>(base[0] * light), cv::saturate_cast<uchar>(base[1] * light),
                                    cv::saturate_cast<uchar>(base[2] * light))});
      }
    }
  }
  return splats;
}

// Second pass: the splats, z-buffered, darker with depth.
void drawSplats(const std::vector<Splat>& splats, const CloudViewOptions& o, const VirtualCamera& cam, cv::Mat& img) {
  cv::Mat zbuf(cam.height, cam.width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  float zmin = std::numeric_limits<float>::infinity(), zmax = -zmin;
  for (const Splat& s : splats) {
    zmin = std::min(zmin, s.z);
    zmax = std::max(zmax, s.z);
  }
  const float zspan = std::max(1e-3f, zmax - zmin);
  for (const Splat& s : splats) {
    const float shade = 1.0f - float(o.depth_shading) * (s.z - zmin) / zspan;
    const cv::Vec3b col(cv::saturate_cast<uchar>(s.color[0] * shade), cv::saturate_cast<uchar>(s.color[1] * shade),
                        cv::saturate_cast<uchar>(s.color[2] * shade));
    const int x0 = cvRound(s.u - 0.5 * (s.size - 1)), y0 = cvRound(s.v - 0.5 * (s.size - 1));
    for (int y = std::max(0, y0); y < std::min(cam.height, y0 + s.size); ++y) {
      float* zrow = zbuf.ptr<float>(y);
      auto* irow = img.ptr<cv::Vec3b>(y);
      for (int x = std::max(0, x0); x < std::min(cam.width, x0 + s.size); ++x)
        if (s.z < zrow[x]) {
          zrow[x] = s.z;
          irow[x] = col;
        }
    }
  }
}

// The detection's (or the nearest segment's) position as a shaded sphere.
void drawMarker(const Eigen::Vector3f& marker, const CloudViewOptions& o, const VirtualCamera& cam, cv::Mat& img) {
  double mu, mv, mz;
  if (marker.allFinite() && cam.project(marker, mu, mv, mz)) {
    // Shaded as a sphere lit from the viewer: brightest (exactly sphere_color) at its centre.
    const double radius = std::max(3.0, cam.focal * o.sphere_radius / mz);
    const int cu = cvRound(mu), cv_ = cvRound(mv), ri = int(std::ceil(radius));
    for (int y = std::max(0, cv_ - ri); y <= std::min(cam.height - 1, cv_ + ri); ++y)
      for (int x = std::max(0, cu - ri); x <= std::min(cam.width - 1, cu + ri); ++x) {
        const double d2 = ((x - cu) * (x - cu) + (y - cv_) * (y - cv_)) / (radius * radius);
        if (d2 > 1.0) continue;
        const double shade = 0.35 + 0.65 * std::sqrt(1.0 - d2);
        img.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uchar>(o.sphere_color[0] * shade),
                                            cv::saturate_cast<uchar>(o.sphere_color[1] * shade),
                                            cv::saturate_cast<uchar>(o.sphere_color[2] * shade));
      }
  }
}

}  // namespace

cv::Mat renderCloudView(const RgbdFrame& frame, const Segmentation* segmentation, const DetectionList* detections,
                        const CloudViewOptions& o) {
  const VirtualCamera cam = makeVirtualCamera(frame, o);
  cv::Mat img(cam.height, cam.width, CV_8UC3, scalar(o.background));
  const std::vector<Splat> splats = cloudSplats(frame, segmentation, cam, o);
  drawSplats(splats, o, cam, img);
  drawMarker(markerPosition(frame, segmentation, detections), o, cam, img);
  char buf[96];
  std::snprintf(buf, sizeof(buf), "yaw %.0f  pitch %.0f  %zu points", o.yaw_deg, o.pitch_deg, splats.size());
  outlinedText(img, buf, {6, cam.height - 8}, 0.45);
  return img;
}

cv::Mat renderPanel(const RgbdFrame& frame, const Segmentation* segmentation, const DetectionList* detections,
                    const std::vector<BoxLabel>& truth, const PanelOptions& options) {
  const cv::Size fs = frameSize(frame);
  std::vector<cv::Mat> views;
  if (options.overlay) views.push_back(renderOverlay(frame, segmentation, detections, truth, options.overlay_options));
  if (options.labels) {
    views.push_back(segmentation ? renderLabels(*segmentation, fs) : cv::Mat(fs, CV_8UC3, cv::Scalar::all(0)));
  }
  if (options.cloud) views.push_back(renderCloudView(frame, segmentation, detections, options.cloud_options));
  if (views.empty()) views.push_back(cv::Mat(fs, CV_8UC3, cv::Scalar::all(0)));
  for (cv::Mat& v : views) v = fitHeight(v, fs.height);
  cv::Mat row;
  cv::hconcat(views, row);
  if (!options.caption) return row;

  std::string text = "seq " + std::to_string(frame.seq);
  text += segmentation ? "   " + std::to_string(segmentation->segments.size()) + " segments" : "   no segments";
  if (const Detection* best = bestDetection(detections)) {
    text += "   best: " + scoreText(*best);
    if (best->segment_id > 0) text += " (segment " + std::to_string(best->segment_id) + ")";
    text += "   " + std::to_string(detections->detections.size()) + " hypotheses";
  } else {
    text += detections ? "   no detection" : "";
  }
  constexpr int kStrip = 26;
  cv::Mat panel(row.rows + kStrip, row.cols, CV_8UC3, cv::Scalar(40, 40, 40));
  row.copyTo(panel(cv::Rect(0, kStrip, row.cols, row.rows)));
  cv::putText(panel, text, {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  return panel;
}

cv::Mat toBgr(const cv::Mat& rgb) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

}  // namespace rgbd::viewer

#include "rgbd/composite/plane_fit.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "rgbd/composite/random.hpp"

namespace rgbd::composite {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Hypothesis {
  Eigen::Vector3f n;
  float d = 0;
};

/// Orients n so that the camera (the origin) is on its positive side; false when degenerate.
bool orient(Hypothesis& h) {
  const float len = h.n.norm();
  if (!(len > 1e-9f)) return false;
  h.n /= len;
  h.d /= len;
  if (h.d < 0) {
    h.n = -h.n;
    h.d = -h.d;
  }
  return true;
}

double tiltDeg(const Eigen::Vector3f& n) {
  const double c = std::clamp(static_cast<double>(-n.y()), -1.0, 1.0);  // n . (0, -1, 0)
  return std::acos(c) * 180.0 / kPi;
}

float threshold(const PlaneFitOptions& o, float z) {
  return static_cast<float>(o.inlier_base_m + o.inlier_quad * z * z);
}

int countInliers(const std::vector<Eigen::Vector3f>& pts, const Hypothesis& h, const PlaneFitOptions& o) {
  int n = 0;
  for (const auto& p : pts) n += std::fabs(h.n.dot(p) + h.d) < threshold(o, p.z());
  return n;
}

/// Least-squares plane (smallest principal axis) of the inliers of h.
Hypothesis refine(const std::vector<Eigen::Vector3f>& pts, const Hypothesis& h, const PlaneFitOptions& o) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3f*> in;
  for (const auto& p : pts)
    if (std::fabs(h.n.dot(p) + h.d) < threshold(o, p.z())) {
      in.push_back(&p);
      mean += p.cast<double>();
    }
  if (in.size() < 3) return h;
  mean /= static_cast<double>(in.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto* p : in) {
    const Eigen::Vector3d q = p->cast<double>() - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Hypothesis r;
  r.n = eig.eigenvectors().col(0).cast<float>();
  r.d = static_cast<float>(-r.n.cast<double>().dot(mean));
  return orient(r) ? r : h;
}

}  // namespace

std::optional<SupportPlane> fitSupportPlane(const cv::Mat& depth_mm, const CameraModel& camera,
                                            const PlaneFitOptions& o, std::string* reason) {
  auto refuse = [&](const std::string& why) -> std::optional<SupportPlane> {
    if (reason) *reason = why;
    return std::nullopt;
  };
  if (depth_mm.type() != CV_16UC1 || depth_mm.cols != camera.width || depth_mm.rows != camera.height)
    return refuse("depth is not CV_16UC1 millimetres on the camera's grid");
  std::vector<Eigen::Vector3f> pts;
  const int step = std::max(1, o.step);
  for (int v = 0; v < depth_mm.rows; v += step)
    for (int u = 0; u < depth_mm.cols; u += step) {
      const float z = depth_mm.at<uint16_t>(v, u) * 0.001f;
      if (z >= o.min_depth_m && z <= o.max_depth_m) pts.push_back(camera.backProject(u, v, z));
    }
  if (static_cast<int>(pts.size()) < o.min_inliers)
    return refuse("only " + std::to_string(pts.size()) + " valid depth samples");

  Rng rng(o.seed);
  Hypothesis best;
  int best_count = 0;
  for (int it = 0; it < o.iterations; ++it) {
    const auto& a = pts[rng.index(static_cast<int>(pts.size()))];
    const auto& b = pts[rng.index(static_cast<int>(pts.size()))];
    const auto& c = pts[rng.index(static_cast<int>(pts.size()))];
    Hypothesis h{(b - a).cross(c - a), 0};
    h.d = -h.n.dot(a);
    if (!orient(h) || tiltDeg(h.n) > o.max_tilt_deg) continue;
    const int count = countInliers(pts, h, o);
    if (count > best_count) {
      best_count = count;
      best = h;
    }
  }
  if (best_count < o.min_inliers)
    return refuse("no plane within " + std::to_string(static_cast<int>(o.max_tilt_deg)) +
                  " deg of up with " + std::to_string(o.min_inliers) + " samples (best " +
                  std::to_string(best_count) + ")");
  best = refine(pts, refine(pts, best, o), o);
  if (tiltDeg(best.n) > o.max_tilt_deg) return refuse("the refined plane tilts more than the limit");

  SupportPlane plane;
  plane.normal = best.n;
  plane.offset = best.d;
  plane.tilt_deg = tiltDeg(best.n);
  plane.inliers = cv::Mat::zeros(depth_mm.size(), CV_8UC1);
  for (int v = 0; v < depth_mm.rows; ++v) {
    const uint16_t* row = depth_mm.ptr<uint16_t>(v);
    uint8_t* m = plane.inliers.ptr<uint8_t>(v);
    for (int u = 0; u < depth_mm.cols; ++u) {
      const float z = row[u] * 0.001f;
      if (z <= 0) continue;
      if (std::fabs(plane.height(camera.backProject(u, v, z))) < threshold(o, z)) m[u] = 255;
    }
  }
  if (o.erode_px > 0)
    cv::erode(plane.inliers, plane.inliers,
              cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * o.erode_px + 1, 2 * o.erode_px + 1)));
  plane.inlier_pixels = cv::countNonZero(plane.inliers);
  if (plane.inlier_pixels == 0) return refuse("the plane has no pixels left after erosion");
  return plane;
}

}  // namespace rgbd::composite

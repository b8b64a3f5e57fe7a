// The renderer: the room box is ray cast per pixel (cheap and exact), every
// object is a triangle mesh z-buffered on top, then a deferred pass shades the
// visible surface (Lambert, ambient + shadowed directional light + a lamp)
// and the Kinect noise model turns the ideal images into sensor images.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "random.hpp"
#include "rgbd/synth/generator.hpp"
#include "render_passes.hpp"
#include "scene.hpp"

namespace rgbd::synth {
namespace {

using render::GBuffer;
using render::View;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNear = 0.05f;


struct ClipVertex {
  Vec3 p;  ///< camera coordinates
  Vec3 b;  ///< barycentric coordinates in the original triangle
};

/// A covered pixel centre: its depth, and its perspective-correct barycentrics in the screen
/// triangle, q_i = w_i z, left unmultiplied so a fragment that fails the depth test costs nothing.
struct Fragment {
  float z, w0, w1, w2;
  const std::array<Vec3, 3>* corners = nullptr;  ///< the corners' barycentrics in the original triangle, null = identity
  Vec3 barycentric() const {
    const float q0 = w0 * z, q1 = w1 * z, q2 = w2 * z;
    if (!corners) return Vec3(q0, q1, q2);
    return q0 * (*corners)[0] + q1 * (*corners)[1] + q2 * (*corners)[2];
  }
};

/// Rasterises one triangle already in front of the near plane: `emit(x, y, fragment)` for
/// every covered pixel centre.
template <typename Emit>
void rasterTriangle(const std::array<Vec3, 3>& s, const std::array<Vec3, 3>* corners, int w, int h, Emit&& emit) {
  // s[i] = (screen x, screen y, 1/z)
  const float area = (s[1].x() - s[0].x()) * (s[2].y() - s[0].y()) - (s[1].y() - s[0].y()) * (s[2].x() - s[0].x());
  if (std::fabs(area) < 1e-4f) return;  // slivers (e.g. at a grid's poles) cover no pixel centre reliably
  // Rounding can push the interpolated 1/z of a thin triangle outside its corners' range.
  const float iz_lo = std::min({s[0].z(), s[1].z(), s[2].z()}), iz_hi = std::max({s[0].z(), s[1].z(), s[2].z()});
  const float inv_area = 1.0f / area;
  const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({s[0].x(), s[1].x(), s[2].x()}))));
  const int x1 = std::min(w - 1, static_cast<int>(std::floor(std::max({s[0].x(), s[1].x(), s[2].x()}))));
  const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({s[0].y(), s[1].y(), s[2].y()}))));
  const int y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({s[0].y(), s[1].y(), s[2].y()}))));
  if (x0 > x1 || y0 > y1) return;
  // Edge function e_i(x, y) = A_i x + B_i y + C_i, normalised so the inside is >= 0.
  float A[3], B[3], C[3];
  for (int i = 0; i < 3; ++i) {
    const Vec3& a = s[(i + 1) % 3];
    const Vec3& b = s[(i + 2) % 3];
    A[i] = (a.y() - b.y()) * inv_area;
    B[i] = (b.x() - a.x()) * inv_area;
    C[i] = (a.x() * b.y() - a.y() * b.x()) * inv_area;
  }
  for (int y = y0; y <= y1; ++y) {
    // The row's covered span from the three edge inequalities A x + (B y + C) >= 0, widened
    // by a pixel for rounding; the per-pixel test below stays exact.
    float lo = static_cast<float>(x0), hi = static_cast<float>(x1);
    bool empty = false;
    for (int i = 0; i < 3; ++i) {
      const float k = B[i] * y + C[i];
      if (A[i] > 1e-12f)
        lo = std::max(lo, -k / A[i] - 1.0f);
      else if (A[i] < -1e-12f)
        hi = std::min(hi, -k / A[i] + 1.0f);
      else if (k < 0)
        empty = true;
    }
    if (empty || lo > hi) continue;
    const int xs = std::max(x0, static_cast<int>(std::ceil(lo))), xe = std::min(x1, static_cast<int>(std::floor(hi)));
    float e0 = A[0] * xs + B[0] * y + C[0];
    float e1 = A[1] * xs + B[1] * y + C[1];
    float e2 = A[2] * xs + B[2] * y + C[2];
    for (int x = xs; x <= xe; ++x, e0 += A[0], e1 += A[1], e2 += A[2]) {
      if (e0 < 0 || e1 < 0 || e2 < 0) continue;
      const float w0 = e0 * s[0].z(), w1 = e1 * s[1].z(), w2 = e2 * s[2].z();
      const float iz = std::clamp(w0 + w1 + w2, iz_lo, iz_hi);
      if (!(iz > 0)) continue;
      emit(x, y, Fragment{1.0f / iz, w0, w1, w2, corners});
    }
  }
}


template <typename Emit>
void rasterMesh(const Mesh& m, const View& v, std::vector<Vec3>& cam, Emit&& emit) {
  // Bounding-sphere cull against the near plane and the four side planes.
  const Vec3 c = v.r_wc.transpose() * (m.centre - v.eye);
  if (c.z() + m.radius < kNear) return;
  const Vec3 planes[4] = {Vec3(v.fx, 0, v.cx).normalized(), Vec3(-v.fx, 0, v.w - 1 - v.cx).normalized(),
                          Vec3(0, v.fy, v.cy).normalized(), Vec3(0, -v.fy, v.h - 1 - v.cy).normalized()};
  for (const Vec3& p : planes)
    if (p.dot(c) < -m.radius - 0.01f) return;
  cam.resize(m.pos.size());
  const Mat3 rt = v.r_wc.transpose();
  for (size_t i = 0; i < m.pos.size(); ++i) cam[i] = rt * (m.pos[i] - v.eye);
  const std::array<Vec3, 3> unit = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  for (size_t t = 0; t < m.tri.size(); ++t) {
    const auto& tr = m.tri[t];
    if (!m.double_sided) {
      const Vec3 n = (m.pos[tr[1]] - m.pos[tr[0]]).cross(m.pos[tr[2]] - m.pos[tr[0]]);
      if (n.dot(v.eye - m.pos[tr[0]]) <= 0) continue;
    }
    const Vec3 p[3] = {cam[tr[0]], cam[tr[1]], cam[tr[2]]};
    auto toScreen = [&](const Vec3& q) {
      const float iz = 1.0f / q.z();
      return Vec3(v.fx * q.x() * iz + v.cx, v.fy * q.y() * iz + v.cy, iz);
    };
    auto emitT = [&](int x, int y, const Fragment& f) { emit(x, y, static_cast<int>(t), f); };
    if (p[0].z() >= kNear && p[1].z() >= kNear && p[2].z() >= kNear) {
      rasterTriangle({toScreen(p[0]), toScreen(p[1]), toScreen(p[2])}, nullptr, v.w, v.h, emitT);
      continue;
    }
    if (p[0].z() < kNear && p[1].z() < kNear && p[2].z() < kNear) continue;
    // Clip against z = near (Sutherland-Hodgman with one plane), then fan.
    ClipVertex in[3] = {{p[0], unit[0]}, {p[1], unit[1]}, {p[2], unit[2]}};
    ClipVertex out[4];
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      const ClipVertex& a = in[i];
      const ClipVertex& b = in[(i + 1) % 3];
      const bool ain = a.p.z() >= kNear, bin = b.p.z() >= kNear;
      if (ain) out[n++] = a;
      if (ain != bin) {
        const float f = (kNear - a.p.z()) / (b.p.z() - a.p.z());
        out[n++] = {a.p + f * (b.p - a.p), a.b + f * (b.b - a.b)};
      }
    }
    for (int i = 1; i + 1 < n; ++i) {
      const std::array<Vec3, 3> corners = {out[0].b, out[i].b, out[i + 1].b};
      rasterTriangle({toScreen(out[0].p), toScreen(out[i].p), toScreen(out[i + 1].p)}, &corners, v.w, v.h, emitT);
    }
  }
}


/// Pass 1, the room: the exit point of the ray from inside the box. Per axis, the distance to
/// the wall the ray heads to, in plain loops that vectorise; then the nearest of the three.
void traceRoom(const Scene& sc, const View& view, GBuffer& gb) {
  const int w = view.w, h = view.h;
  const Vec3 ray_dx = view.rayDx();
  const Vec3 to_hi = sc.room_max - view.eye, to_lo = sc.room_min - view.eye;
  thread_local std::vector<float> wall_t;
  wall_t.resize(3 * static_cast<size_t>(w));
  for (int y = 0; y < h; ++y) {
    const Vec3 r0 = view.rowRay(y);
    for (int a = 0; a < 3; ++a) {
      const float r = r0[a], dx = ray_dx[a], hi = to_hi[a], lo = to_lo[a];
      float* t = wall_t.data() + static_cast<size_t>(a) * w;
      for (int x = 0; x < w; ++x) {
        const float d = r + static_cast<float>(x) * dx;
        const float v = (d > 0 ? hi : lo) / d;
        t[x] = v > 0 ? v : kInf;  // parallel to the walls (or the eye on one)
      }
    }
    const float* t0 = wall_t.data();
    const float* t1 = t0 + w;
    const float* t2 = t1 + w;
    float* zr = gb.z.data() + static_cast<size_t>(y) * w;
    int32_t* fr = gb.tri.data() + static_cast<size_t>(y) * w;
    int32_t* mr = gb.mesh.data() + static_cast<size_t>(y) * w;
    const float r_x = r0.x(), r_y = r0.y(), r_z = r0.z(), dx_x = ray_dx.x(), dx_y = ray_dx.y(), dx_z = ray_dx.z();
    for (int x = 0; x < w; ++x) {
      const float fx = static_cast<float>(x);
      // Face 2a + 1 is the wall at room_max[a], reached when the ray's component a is positive.
      const int32_t f0 = r_x + fx * dx_x > 0 ? 1 : 0, f1 = r_y + fx * dx_y > 0 ? 3 : 2, f2 = r_z + fx * dx_z > 0 ? 5 : 4;
      const float a0 = t0[x], a1 = t1[x], a2 = t2[x];
      const float b01 = std::min(a0, a1);
      const int32_t g01 = a1 < a0 ? f1 : f0;
      zr[x] = std::min(b01, a2);
      fr[x] = a2 < b01 ? f2 : g01;
      mr[x] = -1;
    }
  }
}

/// Pass 2, the meshes, z-buffered over the room.
void zBufferMeshes(const Scene& sc, const View& view, GBuffer& gb) {
  const int w = view.w;
  std::vector<Vec3> cam;
  for (size_t mi = 0; mi < sc.meshes.size(); ++mi) {
    // w by value: were its address taken, the vectorised loops could not trust their bound.
    rasterMesh(sc.meshes[mi], view, cam, [&, w](int x, int y, int t, const Fragment& f) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (f.z < gb.z[i]) {
        const Vec3 b = f.barycentric();
        gb.z[i] = f.z;
        gb.tri[i] = t;
        gb.mesh[i] = static_cast<int32_t>(mi);
        gb.b1[i] = b.y();
        gb.b2[i] = b.z();
      }
    });
  }
}

/// Pass 4, the labels: the box of each bag's visible pixels (bags under min_visible_pixels get none).
std::vector<LabelBox> bagBoxes(const cv::Mat& bag_ids, int bag_count, int min_visible_pixels) {
  const int w = bag_ids.cols, h = bag_ids.rows;
  std::vector<int> count(bag_count + 1, 0);
  std::vector<cv::Point> lo_pt(bag_count + 1, cv::Point(w, h)), hi_pt(bag_count + 1, cv::Point(-1, -1));
  for (int y = 0; y < h; ++y) {
    const uint8_t* brow = bag_ids.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x) {
      const int b = brow[x];
      if (!b) continue;
      ++count[b];
      lo_pt[b].x = std::min(lo_pt[b].x, x);
      lo_pt[b].y = std::min(lo_pt[b].y, y);
      hi_pt[b].x = std::max(hi_pt[b].x, x);
      hi_pt[b].y = std::max(hi_pt[b].y, y);
    }
  }
  std::vector<LabelBox> labels;
  for (int b = 1; b <= bag_count; ++b)
    if (count[b] >= min_visible_pixels) labels.push_back({cv::Rect(lo_pt[b], hi_pt[b] + cv::Point(1, 1)), "backpack"});
  return labels;
}

}  // namespace

void Scene::buildShadowMap(const Vec3& d, int n) {
  shadow.dir = d.normalized();
  const Vec3 helper = std::fabs(shadow.dir.y()) < 0.9f ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
  shadow.right = shadow.dir.cross(helper).normalized();
  shadow.up = shadow.right.cross(shadow.dir).normalized();
  // The map covers every receiver: the room's corners.
  float xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
  for (int k = 0; k < 8; ++k) {
    const Vec3 c((k & 1) ? room_max.x() : room_min.x(), (k & 2) ? room_max.y() : room_min.y(),
                 (k & 4) ? room_max.z() : room_min.z());
    xmin = std::min(xmin, c.dot(shadow.right));
    xmax = std::max(xmax, c.dot(shadow.right));
    ymin = std::min(ymin, c.dot(shadow.up));
    ymax = std::max(ymax, c.dot(shadow.up));
  }
  shadow.size = n;
  shadow.x0 = xmin;
  shadow.y0 = ymin;
  shadow.texel = std::max(xmax - xmin, ymax - ymin) / n;
  shadow.inv_texel = 1.0f / shadow.texel;
  shadow.depth.assign(static_cast<size_t>(n) * n, kInf);
  for (const Mesh& m : meshes) {
    if (!m.casts_shadow) continue;
    for (const auto& t : m.tri) {
      std::array<Vec3, 3> s;
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = m.pos[t[k]];
        // Orthographic: 1/z is replaced by the depth itself, interpolated linearly below.
        s[k] = Vec3((p.dot(shadow.right) - shadow.x0) / shadow.texel - 0.5f,
                    (p.dot(shadow.up) - shadow.y0) / shadow.texel - 0.5f, p.dot(shadow.dir));
      }
      // rasterTriangle interpolates the third coordinate and returns its inverse; feed it
      // 1/depth so the emitted value is the linear depth's harmonic mean (close enough at 1 cm texels).
      const float offset = 100.0f;  // keep depths positive
      for (auto& q : s) q.z() = 1.0f / (q.z() + offset);
      rasterTriangle(s, nullptr, n, n, [&](int x, int y, const Fragment& f) {
        float& dst = shadow.depth[static_cast<size_t>(y) * n + x];
        dst = std::min(dst, f.z - offset);
      });
    }
  }
}

void buildFloorLightMap(Scene& sc) {
  FloorLightMap& fl = sc.floor_light;
  const float texel = 0.01f;
  fl.x0 = sc.room_min.x();
  fl.z0 = sc.room_min.z();
  fl.inv_texel = 1.0f / texel;
  fl.nx = static_cast<int>(std::ceil((sc.room_max.x() - sc.room_min.x()) / texel)) + 2;
  fl.nz = static_cast<int>(std::ceil((sc.room_max.z() - sc.room_min.z()) / texel)) + 2;
  fl.lit.resize(static_cast<size_t>(fl.nx) * fl.nz);
  const float ns = std::max(1e-3f, -sc.shadow.dir.y());
  const float slope = std::sqrt(std::max(0.0f, 1 - ns * ns)) / ns;
  for (int iz = 0; iz < fl.nz; ++iz)
    for (int ix = 0; ix < fl.nx; ++ix) {
      const Vec3 p(fl.x0 + (ix + 0.5f) * texel, 0.01f, fl.z0 + (iz + 0.5f) * texel);
      fl.lit[static_cast<size_t>(iz) * fl.nx + ix] = static_cast<uint8_t>(sc.shadow.visibility(p, slope) * 255.0f + 0.5f);
    }
}

SequenceGenerator::SequenceGenerator(const SequenceSpec& spec, uint64_t seed)
    : spec_(spec), seed_(seed), scene_(buildScene(spec, seed)) {}
SequenceGenerator::~SequenceGenerator() = default;
SequenceGenerator::SequenceGenerator(SequenceGenerator&&) noexcept = default;
SequenceGenerator& SequenceGenerator::operator=(SequenceGenerator&&) noexcept = default;

int SequenceGenerator::size() const { return spec_.frames; }

SynthFrame SequenceGenerator::render(int index) const {
  if (index < 0 || index >= spec_.frames)
    throw std::out_of_range("frame " + std::to_string(index) + " is outside 0.." + std::to_string(spec_.frames - 1));
  const Scene& sc = *scene_;
  const CameraModel& cm = spec_.camera_model;
  View view;
  cameraPose(spec_, seed_, index, view.r_wc, view.eye);
  view.fx = static_cast<float>(cm.fx);
  view.fy = static_cast<float>(cm.fy);
  view.cx = static_cast<float>(cm.cx);
  view.cy = static_cast<float>(cm.cy);
  view.w = cm.width;
  view.h = cm.height;
  // Reused per thread: fresh buffers per frame cost page faults.
  thread_local GBuffer gb;
  gb.resize(static_cast<size_t>(view.w) * view.h);
  traceRoom(sc, view, gb);
  zBufferMeshes(sc, view, gb);
  SynthFrame out;
  cv::Mat color, depth;
  render::shade(sc, spec_.lighting, view, gb, color, depth, out.bag_ids);
  out.labels = bagBoxes(out.bag_ids, sc.bag_count, spec_.min_visible_pixels);
  // Pass 5, the sensor.
  const uint64_t frame_seed = mixSeed(seed_, static_cast<uint64_t>(index));
  KinectNoiseModel noise(spec_.noise);
  out.frame.depth = noise.applyDepth(depth, frame_seed);
  noise.applyColor(color, frame_seed + 1);
  out.true_depth = depth;
  out.frame.color = color;
  out.frame.camera = cm;
  out.frame.utime = spec_.start_utime + static_cast<int64_t>(std::llround(index * 1e6 / spec_.frame_rate));
  out.frame.seq = index;
  out.frame.source = "synth:" + spec_.name;
  return out;
}


void cameraPose(const SequenceSpec& spec, uint64_t seed, int index, Mat3& r_wc, Vec3& t_wc) {
  const CameraPath& cp = spec.camera;
  const float t = spec.frames > 1 ? static_cast<float>(index) / (spec.frames - 1) : 0.0f;
  const float s = t * t * (3 - 2 * t);  // smooth start and stop
  Vec3 eye = cp.start + s * (cp.end - cp.start);
  const Vec3 look = cp.look_start + s * (cp.look_end - cp.look_start);
  const float time = static_cast<float>(index / spec.frame_rate);
  float yaw = 0, pitch = 0, roll = 0;
  Rng rng(mixSeed(seed, 0xca3e7a));
  // A sum of sinusoids with random phases: smooth tremor, the same for every call.
  auto tremor = [&](float amp) {
    float v = 0;
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(rng.uniform(0.3, 2.5)), ph = static_cast<float>(rng.uniform(0, 6.2832));
      v += amp / 3 * std::sin(6.2832f * f * time + ph);
    }
    return v;
  };
  if (cp.rig == CameraRig::kHandHeld) {
    eye += Vec3(tremor(cp.jitter_m), tremor(cp.jitter_m), tremor(cp.jitter_m));
    yaw = tremor(cp.jitter_deg);
    pitch = tremor(cp.jitter_deg);
    roll = tremor(cp.jitter_deg) + 1.5f * cp.jitter_deg * static_cast<float>(std::sin(0.7 * time));
    Rng white(mixSeed(seed, 1000 + index));
    yaw += static_cast<float>(white.gaussian()) * 0.15f * cp.jitter_deg;
    pitch += static_cast<float>(white.gaussian()) * 0.15f * cp.jitter_deg;
  } else {
    // Robot: smooth and level, a little vibration from the floor.
    pitch = 0.1f * std::sin(6.2832f * 3.1f * time);
    roll = 0.1f * std::sin(6.2832f * 2.3f * time + 1.0f);
  }
  const Vec3 f = (look - eye).normalized();
  const Vec3 up(0, 1, 0);
  const Vec3 right = up.cross(f).normalized();
  const Vec3 down = -(up - up.dot(f) * f).normalized();
  Mat3 base;
  base.col(0) = right;
  base.col(1) = down;
  base.col(2) = f;
  // Tremor in the camera frame (camera y is down, so yaw turns about it).
  const Mat3 jitter = (Eigen::AngleAxisf(yaw * static_cast<float>(M_PI) / 180, Vec3::UnitY()) *
                       Eigen::AngleAxisf(pitch * static_cast<float>(M_PI) / 180, Vec3::UnitX()) *
                       Eigen::AngleAxisf(roll * static_cast<float>(M_PI) / 180, Vec3::UnitZ()))
                          .toRotationMatrix();
  r_wc = base * jitter;
  t_wc = eye;
}

}  // namespace rgbd::synth

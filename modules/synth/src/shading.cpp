// Pass 3 of the renderer (render_passes.hpp): deferred shading of the G-buffer. Per row, first
// the surface of each pixel (normal, albedo, sun), then the lamp and the tone curve in a loop
// that vectorises.
#include <algorithm>
#include <array>
#include <cmath>

#include "render_passes.hpp"

namespace rgbd::synth::render {
namespace {

/// Linear radiance to 8-bit sRGB through a table, indexed by radiance * 4096 in [0, 4096].
const std::array<uint8_t, 4097> kSrgbLut = [] {
    std::array<uint8_t, 4097> t{};
    for (int i = 0; i <= 4096; ++i) {
      const double l = i / 4096.0;
      const double s = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
      t[i] = static_cast<uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255.0));
    }
    return t;
}();

/// What is constant over a room face: its inward normal, material, texture axes and the
/// ambient and sun terms.
struct RoomFace {
  Vec3 n;
  int material, u_axis, v_axis;
  float ambient, ns, slope;
};

std::array<RoomFace, 6> roomFaces(const Scene& sc, const Lighting& L) {
  const Vec3 sun_dir = sc.shadow.dir;
  std::array<RoomFace, 6> faces;
  for (int f = 0; f < 6; ++f) {
    RoomFace& rf = faces[f];
    const int a = f / 2;
    rf.n = Vec3::Zero();
    rf.n[a] = (f % 2) ? -1.0f : 1.0f;
    rf.material = a == 1 ? ((f % 2) ? sc.ceiling_material : sc.floor_material) : sc.wall_material;
    rf.u_axis = a == 0 ? 2 : 0;
    rf.v_axis = a == 1 ? 2 : 1;
    rf.ambient = L.ambient * (0.7f + 0.3f * rf.n.y());
    rf.ns = -rf.n.dot(sun_dir);
    rf.slope = rf.ns > 0 ? std::sqrt(std::max(0.0f, 1 - rf.ns * rf.ns)) / rf.ns : 0.0f;
  }
  return faces;
}

constexpr int kFloor = 2;
/// One row of surface attributes (structure of arrays for the vectorised pass).
enum Attr { kPx, kPy, kPz, kNx, kNy, kNz, kAlbR, kAlbG, kAlbB, kLight, kEmissive, kAttrs };

/// First per row: each pixel's point, normal, albedo and ambient + sun light; its ideal depth and bag id.
void surfaceRow(const Scene& sc, const Lighting& L, const View& view, const GBuffer& gb,
                const std::array<RoomFace, 6>& faces, int y, float* const* A, float* drow, uint8_t* brow) {
  const int w = view.w;
  const Vec3 sun_dir = sc.shadow.dir;
  const bool sun_on = L.sun > 0;
  const Vec3 r0 = view.rowRay(y), ray_dx = view.rayDx();
  const size_t row = static_cast<size_t>(y) * w;
  for (int x = 0; x < w; ++x) {
    const size_t i = row + x;
    const float z = gb.z[i];
    drow[x] = std::isfinite(z) ? z : 0.0f;
    const Vec3 P = view.eye + z * (r0 + static_cast<float>(x) * ray_dx);
    const int mesh = gb.mesh[i];
    Vec3 n;
    Vec2 uv;
    int mat;
    float ambient, ns, slope;
    if (mesh < 0) {
      const RoomFace& rf = faces[gb.tri[i]];
      n = rf.n;
      uv = Vec2(P[rf.u_axis], P[rf.v_axis]);
      mat = rf.material;
      ambient = rf.ambient;
      ns = rf.ns;
      slope = rf.slope;
    } else {
      const Mesh& m = sc.meshes[mesh];
      const auto& t = m.tri[gb.tri[i]];
      const float b1 = gb.b1[i], b2 = gb.b2[i], b0 = 1.0f - b1 - b2;
      n = b0 * m.nrm[t[0]] + b1 * m.nrm[t[1]] + b2 * m.nrm[t[2]];
      n *= 1.0f / n.norm();
      uv = b0 * m.uv[t[0]] + b1 * m.uv[t[1]] + b2 * m.uv[t[2]];
      if (m.double_sided && n.dot(view.eye - P) < 0) n = -n;
      mat = m.material;
      brow[x] = static_cast<uint8_t>(m.bag);
      ambient = L.ambient * (0.7f + 0.3f * n.y());
      ns = -n.dot(sun_dir);
      slope = ns > 0 ? std::sqrt(std::max(0.0f, 1 - ns * ns)) / ns : 0.0f;
    }
    const Material& M = sc.materials[mat];
    Vec3 albedo = M.colour;
    if (M.texture >= 0) albedo = albedo.cwiseProduct(sc.textures[M.texture].sample(uv.x() * M.uv_scale.x(), uv.y() * M.uv_scale.y()));
    float light = ambient;
    if (ns > 0 && sun_on && !M.emissive) {
      const float vis = (mesh < 0 && gb.tri[i] == kFloor) ? sc.floor_light.visibility(P.x(), P.z())
                                                          : sc.shadow.visibility(P + 0.01f * n, slope);
      light += L.sun * ns * vis;
    }
    A[kPx][x] = P.x();
    A[kPy][x] = P.y();
    A[kPz][x] = P.z();
    A[kNx][x] = n.x();
    A[kNy][x] = n.y();
    A[kNz][x] = n.z();
    A[kAlbR][x] = albedo.x();
    A[kAlbG][x] = albedo.y();
    A[kAlbB][x] = albedo.z();
    A[kLight][x] = light;
    A[kEmissive][x] = M.emissive ? 1.0f : 0.0f;
  }
}

/// Then the lamp (Lambert, soft inverse-square fall-off 1 + d^2 / 9) and the exposure;
/// emissive surfaces show their colour as radiance.
void toneRow(const Scene& sc, const Lighting& L, float* const* A, int w, int32_t* li, uint8_t* crow) {
  const float lx = sc.lamp_pos.x(), ly = sc.lamp_pos.y(), lz = sc.lamp_pos.z();
  const float lamp_power = L.lamp, exposure = L.exposure;
  for (int x = 0; x < w; ++x) {
    const float tx = lx - A[kPx][x], ty = ly - A[kPy][x], tz = lz - A[kPz][x];
    const float facing = A[kNx][x] * tx + A[kNy][x] * ty + A[kNz][x] * tz;
    const float d2 = tx * tx + ty * ty + tz * tz;
    const float lamp = lamp_power * std::max(facing, 0.0f) / (std::sqrt(d2) * (1.0f + d2 / 9.0f));
    const float e = A[kEmissive][x];  // 0 or 1
    const float gain = e + (1.0f - e) * ((A[kLight][x] + lamp) * exposure);
    li[3 * x + 0] = static_cast<int32_t>(std::min(std::max(A[kAlbR][x] * gain, 0.0f), 1.0f) * 4096.0f);
    li[3 * x + 1] = static_cast<int32_t>(std::min(std::max(A[kAlbG][x] * gain, 0.0f), 1.0f) * 4096.0f);
    li[3 * x + 2] = static_cast<int32_t>(std::min(std::max(A[kAlbB][x] * gain, 0.0f), 1.0f) * 4096.0f);
  }
  for (int k = 0; k < 3 * w; ++k) crow[k] = kSrgbLut[li[k]];
}

}  // namespace

void shade(const Scene& sc, const Lighting& lighting, const View& view, const GBuffer& gb, cv::Mat& color,
           cv::Mat& depth, cv::Mat& bag_ids) {
  const int w = view.w, h = view.h;
  color.create(h, w, CV_8UC3);
  depth.create(h, w, CV_32FC1);
  bag_ids = cv::Mat(h, w, CV_8UC1, cv::Scalar(0));
  const std::array<RoomFace, 6> faces = roomFaces(sc, lighting);
  thread_local std::vector<float> attr;
  attr.resize(static_cast<size_t>(kAttrs) * w);
  float* A[kAttrs];
  for (int k = 0; k < kAttrs; ++k) A[k] = attr.data() + static_cast<size_t>(k) * w;
  thread_local std::vector<int32_t> lut_index;
  lut_index.resize(3 * static_cast<size_t>(w));
  for (int y = 0; y < h; ++y) {
    surfaceRow(sc, lighting, view, gb, faces, y, A, depth.ptr<float>(y), bag_ids.ptr<uint8_t>(y));
    toneRow(sc, lighting, A, w, lut_index.data(), color.ptr<uint8_t>(y));
  }
}

}  // namespace rgbd::synth::render

// A backpack's meshes in its own frame (mesh_builders' primitives): the body as a deformed
// superquadric with fabric creases, a front pocket, a lid, compression straps with buckles,
// shoulder straps and a grab handle. The scene builder gives them materials and a pose.
#include <algorithm>
#include <cmath>

#include "scene.hpp"

namespace rgbd::synth {
namespace {

float spow(float x, float e) { return std::copysign(std::pow(std::fabs(x), e), x); }

/// Flips a closed mesh whose triangles wind inwards (signed volume < 0).
void orientOutward(Mesh& m) {
  double vol = 0;
  for (const auto& t : m.tri) vol += m.pos[t[0]].dot(m.pos[t[1]].cross(m.pos[t[2]]));
  if (vol >= 0) return;
  for (auto& t : m.tri) std::swap(t[1], t[2]);
  for (Vec3& n : m.nrm) n = -n;
}

/// The body's shape: a superquadric of half-width a, height 2 hb and half-depth c, rounder on top,
/// sagging at the bottom and bulging at the front when less full, with creases.
struct BodyShape {
  float s, full, a, hb, c, e1, e2, bulge, wrinkle, wph1, wph2;
  BodyShape(const BagSpec& b, uint64_t wrinkle_seed)
      : s(b.scale),
        full(std::clamp(b.fullness, 0.0f, 1.0f)),
        a(0.16f * s),
        hb(0.22f * s),
        c((0.06f + 0.05f * full) * s),
        e1(0.42f),
        e2(0.32f + 0.25f * (1 - full)),
        bulge(0.35f * full + 0.1f),
        wrinkle((0.002f + 0.007f * (1 - full)) * s),
        wph1(static_cast<float>((wrinkle_seed & 0xff) / 40.0)),
        wph2(static_cast<float>(((wrinkle_seed >> 8) & 0xff) / 40.0)) {}

  Vec3 at(float u, float v) const {
    const float w = 6.2832f * u - 3.1416f, e = 1.5708f - 3.1416f * v;
    float X = a * spow(std::cos(e), e1) * spow(std::cos(w), e2);
    float Y = hb * spow(std::sin(e), e1);
    float Z = c * spow(std::cos(e), e1) * spow(std::sin(w), e2);
    const float yn = Y / hb;
    X *= 1 - 0.12f * std::max(0.0f, yn) + 0.08f * (1 - full) * std::max(0.0f, -yn);  // rounded top, sagging bottom
    Z *= 1 - 0.35f * (1 - full) * std::max(0.0f, yn);
    if (Z < 0) Z -= bulge * c * std::max(0.0f, 1 - (X / a) * (X / a)) * std::max(0.0f, 1 - yn * yn);
    // Creases of the fabric: a radial displacement (larger when slack).
    const float r = std::sqrt(X * X + Z * Z) + 1e-6f;
    const float k = wrinkle * std::sin(23.0f * u + 3.0f * std::sin(7.0f * v + wph1)) * std::sin(11.0f * v + wph2);
    X += k * X / r;
    Z += k * Z / r;
    return Vec3(X, Y + hb, Z);
  }

  /// The front surface depth of the body at height y (local), sampled along the front centre line.
  float frontZ(float y) const {
    const float yn = std::clamp((y - hb) / hb, -0.999f, 0.999f);
    const float e = std::asin(spow(yn, 1.0f / e1));
    const float v = (1.5708f - e) / 3.1416f;
    return at(0.25f, v).z();
  }
};

/// The front pocket, lower front: an ellipsoid-like cap of half-width pa, half-height pb, depth pc at y = py.
struct Pocket {
  float pa, pb, pc, py, pz;
  explicit Pocket(const BodyShape& body)
      : pa(0.12f * body.s),
        pb(0.09f * body.s),
        pc((0.02f + 0.025f * body.full) * body.s),
        py(0.13f * body.s),
        pz(body.frontZ(py) + pc * 0.35f) {}
  Mesh mesh() const {
    Mesh m = makeGrid(32, 14, [&](float u, float v) {
      const float w = 6.2832f * u - 3.1416f, e = 1.5708f - 3.1416f * v;
      return Vec3(pa * spow(std::cos(e), 0.5f) * spow(std::cos(w), 0.4f), py + pb * spow(std::sin(e), 0.5f),
                  pz + pc * spow(std::cos(e), 0.5f) * spow(std::sin(w), 0.4f));
    }, true);
    orientOutward(m);
    return m;
  }
  /// Its front surface's z at (x, y); far behind (1e9) outside it.
  float frontZ(float x, float y) const {
    const float dy = (y - py) / pb, dx = x / pa;
    const float q = 1 - dy * dy - dx * dx;
    return q > 0 ? pz - pc * std::sqrt(q) : 1e9f;
  }
};

/// The lid over the top, tilted forward.
Mesh lidMesh(const BodyShape& body) {
  const float s = body.s;
  const float fa = 0.15f * s, fb = 0.028f * s, fc = body.c * 1.05f + 0.01f * s;
  Mesh lid = makeGrid(32, 10, [&](float u, float v) {
    const float w = 6.2832f * u - 3.1416f, e = 1.5708f - 3.1416f * v;
    return Vec3(fa * spow(std::cos(e), 0.6f) * spow(std::cos(w), 0.35f), fb * spow(std::sin(e), 0.6f),
                fc * spow(std::cos(e), 0.6f) * spow(std::sin(w), 0.35f));
  }, true);
  orientOutward(lid);
  lid.transform(axisAngle(Vec3(1, 0, 0), 12),
                Vec3(0, 2 * body.hb * (1 - 0.08f * (1 - body.full)) - 0.02f * s, -0.012f * s));
  return lid;
}

/// Compression straps down the front, over the pocket, each with a buckle.
void frontStraps(const BodyShape& body, const Pocket& pocket, std::vector<BagPart>& parts) {
  const float s = body.s;
  for (int sx = -1; sx <= 1; sx += 2) {
    const float x = sx * 0.065f * s;
    std::vector<Vec3> line;
    for (int i = 0; i <= 14; ++i) {
      const float y = 2 * body.hb * 0.86f - i * (2 * body.hb * 0.86f - 0.03f * s) / 14;
      const float z = std::min(body.frontZ(y) * std::sqrt(std::max(0.05f, 1 - (x / body.a) * (x / body.a))),
                               pocket.frontZ(x, y)) -
                      0.005f * s;
      line.emplace_back(x, y, z);
    }
    parts.push_back({makeTube(line, Vec3(1, 0, 0), 0.025f * s, 0.004f * s), BagPart::kStrap});
    Mesh buckle = makeBox(Vec3(0.017f * s, 0.012f * s, 0.004f * s));
    buckle.transform(Mat3::Identity(), line[5] - Vec3(0, 0, 0.004f * s));
    parts.push_back({std::move(buckle), BagPart::kBuckle});
  }
}

/// Shoulder straps on the back, looping out, and a grab handle on top.
void backStrapsAndHandle(const BodyShape& body, std::vector<BagPart>& parts) {
  const float s = body.s, hb = body.hb, c = body.c;
  for (int sx = -1; sx <= 1; sx += 2) {
    std::vector<Vec3> line;
    for (int i = 0; i <= 12; ++i) {
      const float f = i / 12.0f;
      line.emplace_back(sx * (0.07f + 0.03f * f) * s, 2 * hb * (0.85f - 0.78f * f),
                        c * 0.9f + 0.05f * s * std::sin(3.1416f * f));
    }
    parts.push_back({makeTube(line, Vec3(1, 0, 0), 0.055f * s, 0.015f * s), BagPart::kStrap});
  }
  std::vector<Vec3> line;
  for (int i = 0; i <= 8; ++i) {
    const float f = i / 8.0f;
    line.emplace_back((f - 0.5f) * 0.08f * s, 2 * hb - 0.01f * s + 0.035f * s * std::sin(3.1416f * f), c * 0.4f);
  }
  parts.push_back({makeTube(line, Vec3(0, 0, 1), 0.02f * s, 0.006f * s), BagPart::kStrap});
}

}  // namespace

std::vector<BagPart> bagParts(const BagSpec& b, uint64_t wrinkle_seed) {
  const BodyShape body(b, wrinkle_seed);
  std::vector<BagPart> parts;
  Mesh m = makeGrid(48, 24, [&](float u, float v) { return body.at(u, v); }, true);
  orientOutward(m);
  parts.push_back({std::move(m), BagPart::kBody});
  const Pocket pocket(body);
  parts.push_back({pocket.mesh(), BagPart::kPocket});
  parts.push_back({lidMesh(body), BagPart::kLid});
  frontStraps(body, pocket, parts);
  backStrapsAndHandle(body, parts);
  return parts;
}

}  // namespace rgbd::synth

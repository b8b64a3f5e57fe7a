#include <algorithm>
#include <cmath>

#include "scene.hpp"

namespace rgbd::synth {

void Mesh::updateBounds() {
  if (pos.empty()) return;
  Vec3 lo = pos[0], hi = pos[0];
  for (const Vec3& p : pos) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  centre = 0.5f * (lo + hi);
  radius = 0.5f * (hi - lo).norm();
}

void Mesh::append(const Mesh& o) {
  const int base = static_cast<int>(pos.size());
  pos.insert(pos.end(), o.pos.begin(), o.pos.end());
  nrm.insert(nrm.end(), o.nrm.begin(), o.nrm.end());
  uv.insert(uv.end(), o.uv.begin(), o.uv.end());
  for (const auto& t : o.tri) tri.push_back(t + Eigen::Vector3i(base, base, base));
}

void Mesh::transform(const Mat3& r, const Vec3& t) {
  for (Vec3& p : pos) p = r * p + t;
  for (Vec3& n : nrm) n = r * n;
}

Mat3 yawMatrix(float yaw_deg) { return axisAngle(Vec3(0, 1, 0), yaw_deg); }

Mat3 axisAngle(const Vec3& axis, float deg) {
  return Eigen::AngleAxisf(deg * static_cast<float>(M_PI) / 180.0f, axis.normalized()).toRotationMatrix();
}

Mesh makeBox(const Vec3& h) {
  Mesh m;
  // Each face: normal axis n, tangent axes a, b; uv in metres along a and b.
  const int axes[3][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}};
  for (const auto& ax : axes) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      const int n = ax[0];
      int a = ax[1], b = ax[2];
      if (sgn < 0) std::swap(a, b);  // keep counter-clockwise winding seen from outside
      const int base = static_cast<int>(m.pos.size());
      const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Vec3 p;
        p[n] = sgn * h[n];
        p[a] = su[k] * h[a];
        p[b] = sv[k] * h[b];
        Vec3 nn = Vec3::Zero();
        nn[n] = static_cast<float>(sgn);
        m.pos.push_back(p);
        m.nrm.push_back(nn);
        m.uv.emplace_back(p[a] + h[a], p[b] + h[b]);
      }
      m.tri.emplace_back(base, base + 1, base + 2);
      m.tri.emplace_back(base, base + 2, base + 3);
    }
  }
  return m;
}

Mesh makeCylinder(float r, float height, int seg, bool caps) {
  Mesh m;
  for (int i = 0; i <= seg; ++i) {
    const float a = 2.0f * static_cast<float>(M_PI) * i / seg;
    const Vec3 n(std::cos(a), 0, std::sin(a));
    for (int k = 0; k < 2; ++k) {
      m.pos.emplace_back(r * n.x(), k * height, r * n.z());
      m.nrm.push_back(n);
      m.uv.emplace_back(a * r, k * height);
    }
  }
  for (int i = 0; i < seg; ++i) {
    const int a = 2 * i, b = 2 * i + 2;
    m.tri.emplace_back(a, a + 1, b + 1);
    m.tri.emplace_back(a, b + 1, b);
  }
  if (caps) {
    for (int k = 0; k < 2; ++k) {
      const int c = static_cast<int>(m.pos.size());
      const float y = k * height;
      const Vec3 n(0, k ? 1.0f : -1.0f, 0);
      m.pos.emplace_back(0, y, 0);
      m.nrm.push_back(n);
      m.uv.emplace_back(0, 0);
      for (int i = 0; i <= seg; ++i) {
        const float a = 2.0f * static_cast<float>(M_PI) * i / seg;
        m.pos.emplace_back(r * std::cos(a), y, r * std::sin(a));
        m.nrm.push_back(n);
        m.uv.emplace_back(r * std::cos(a), r * std::sin(a));
      }
      for (int i = 0; i < seg; ++i) {
        if (k)
          m.tri.emplace_back(c, c + 2 + i, c + 1 + i);
        else
          m.tri.emplace_back(c, c + 1 + i, c + 2 + i);
      }
    }
  }
  return m;
}

Mesh makeGrid(int nu, int nv, const std::function<Vec3(float, float)>& f, bool wrap_u) {
  Mesh m;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const float u = static_cast<float>(i) / nu, v = static_cast<float>(j) / nv;
      m.pos.push_back(f(u, v));
      m.uv.emplace_back(u, v);
    }
  const int row = nu + 1;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      m.tri.emplace_back(a, c, d);
      m.tri.emplace_back(a, d, b);
    }
  // Smooth normals from the faces; the seam of a wrapped grid is averaged across.
  m.nrm.assign(m.pos.size(), Vec3::Zero());
  for (const auto& t : m.tri) {
    const Vec3 n = (m.pos[t[1]] - m.pos[t[0]]).cross(m.pos[t[2]] - m.pos[t[0]]);
    for (int k = 0; k < 3; ++k) m.nrm[t[k]] += n;
  }
  if (wrap_u)
    for (int j = 0; j <= nv; ++j) {
      const Vec3 s = m.nrm[j * row] + m.nrm[j * row + nu];
      m.nrm[j * row] = m.nrm[j * row + nu] = s;
    }
  // Poles (all vertices of a row at one point) share one normal.
  for (int j = 0; j <= nv; j += nv) {
    Vec3 s = Vec3::Zero();
    bool pole = true;
    for (int i = 0; i <= nu; ++i) {
      s += m.nrm[j * row + i];
      if ((m.pos[j * row + i] - m.pos[j * row]).squaredNorm() > 1e-10f) pole = false;
    }
    if (pole)
      for (int i = 0; i <= nu; ++i) m.nrm[j * row + i] = s;
  }
  for (Vec3& n : m.nrm) {
    const float l = n.norm();
    n = l > 0 ? Vec3(n / l) : Vec3(0, 1, 0);
  }
  return m;
}

Mesh makeTube(const std::vector<Vec3>& c, const Vec3& side, float width, float thickness) {
  // A flat strap: a rectangle of width x thickness swept along the centre line.
  Mesh m;
  const int n = static_cast<int>(c.size());
  float length = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 tangent = (c[std::min(i + 1, n - 1)] - c[std::max(i - 1, 0)]).normalized();
    const Vec3 s = side.normalized();
    const Vec3 out = tangent.cross(s).normalized();
    if (i > 0) length += (c[i] - c[i - 1]).norm();
    const Vec3 corners[4] = {s * width * 0.5f + out * thickness * 0.5f, -s * width * 0.5f + out * thickness * 0.5f,
                             -s * width * 0.5f - out * thickness * 0.5f, s * width * 0.5f - out * thickness * 0.5f};
    const Vec3 normals[4] = {out, out, -out, -out};
    for (int k = 0; k < 4; ++k) {
      m.pos.push_back(c[i] + corners[k]);
      m.nrm.push_back(normals[k]);
      m.uv.emplace_back(k < 2 ? (k == 0 ? 0.0f : 1.0f) : (k == 2 ? 1.0f : 0.0f), length);
    }
  }
  for (int i = 0; i + 1 < n; ++i) {
    const int a = 4 * i, b = 4 * (i + 1);
    for (int k = 0; k < 4; ++k) {
      const int k2 = (k + 1) % 4;
      m.tri.emplace_back(a + k, b + k, b + k2);
      m.tri.emplace_back(a + k, b + k2, a + k2);
    }
  }
  m.double_sided = true;  // winding of a swept strip depends on the sweep direction
  return m;
}

}  // namespace rgbd::synth

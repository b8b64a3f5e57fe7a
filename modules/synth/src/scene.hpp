#pragma once
// Internal scene representation: triangle meshes over a room box, materials
// with textures, lights and a shadow map. Not part of the public API.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "rgbd/synth/generator.hpp"

namespace rgbd::synth {

using Vec2 = Eigen::Vector2f;
using Vec3 = Eigen::Vector3f;
using Mat3 = Eigen::Matrix3f;

/// RGB texture in linear units (albedo or a ~1 modulation), sampled with wrap-around.
/// Built as floats, then packed to 8 bits per channel (finalize) so the per-pixel
/// lookups stay in cache.
struct Texture {
  int width = 0, height = 0;
  std::vector<Vec3> texels;     ///< while building
  std::vector<uint32_t> packed; ///< after finalize(): R | G << 8 | B << 16, value = byte * scale
  float scale = 1.0f / 255.0f;
  void finalize() {
    float mx = 1e-6f;
    for (const Vec3& t : texels) mx = std::max(mx, t.maxCoeff());
    scale = mx / 255.0f;
    packed.resize(texels.size());
    for (size_t i = 0; i < texels.size(); ++i) {
      uint32_t v = 0;
      for (int c = 0; c < 3; ++c)
        v |= static_cast<uint32_t>(std::clamp(texels[i][c] / scale + 0.5f, 0.0f, 255.0f)) << (8 * c);
      packed[i] = v;
    }
  }
  /// Sizes are powers of two (checked by Scene::addTexture), so wrapping is a mask.
  Vec3 sample(float u, float v) const {
    const int x = static_cast<int>(std::floor(u * width)) & (width - 1);
    const int y = static_cast<int>(std::floor(v * height)) & (height - 1);
    const uint32_t p = packed[static_cast<size_t>(y) * width + x];
    return Vec3(static_cast<float>(p & 0xff), static_cast<float>((p >> 8) & 0xff), static_cast<float>((p >> 16) & 0xff)) * scale;
  }
};

struct Material {
  Vec3 colour{0.5f, 0.5f, 0.5f};  ///< linear albedo, multiplied with the texture
  int texture = -1;               ///< index into Scene::textures, -1 = none
  Vec2 uv_scale{1, 1};            ///< texture tiles per uv unit (uv of boxes is in metres)
  bool emissive = false;          ///< ceiling lights: colour is radiance, no shading
};

struct Mesh {
  std::vector<Vec3> pos;     ///< world metres
  std::vector<Vec3> nrm;     ///< per vertex, unit
  std::vector<Vec2> uv;
  std::vector<Eigen::Vector3i> tri;
  int material = 0;
  int bag = 0;               ///< 0 = not a bag, k = part of bag k
  bool double_sided = false;
  bool casts_shadow = true;
  Vec3 centre{0, 0, 0};      ///< bounding sphere
  float radius = 0;
  void updateBounds();
  void append(const Mesh& other);  ///< same material assumed
  void transform(const Mat3& r, const Vec3& t);
};

/// Mesh builders (mesh_builders.cpp).
Mesh makeBox(const Vec3& half);                                  ///< centred at 0, uv in metres
Mesh makeCylinder(float radius, float height, int segments, bool caps);  ///< base at y = 0
Mesh makeGrid(int nu, int nv, const std::function<Vec3(float, float)>& surface, bool wrap_u);
Mesh makeTube(const std::vector<Vec3>& centre, const Vec3& side, float width, float thickness);
/// One mesh of a backpack (bag_mesh.cpp) and what it is, for its material.
struct BagPart {
  Mesh mesh;
  enum Kind { kBody, kPocket, kLid, kStrap, kBuckle } kind;
};
/// A backpack's parts in its own frame (standing, foot at y = 0, front towards -z), in the order
/// body, pocket, lid, front straps and buckles, shoulder straps, handle. wrinkle_seed: the creases.
std::vector<BagPart> bagParts(const BagSpec& bag, uint64_t wrinkle_seed);
Mat3 yawMatrix(float yaw_deg);
Mat3 axisAngle(const Vec3& axis, float deg);

struct ShadowMap {
  Vec3 dir, right, up;  ///< light frame: dir = direction light travels
  float x0 = 0, y0 = 0, texel = 0.02f;
  int size = 0;
  std::vector<float> depth;  ///< along dir; +inf = lit
  /// 1 = lit, 0 = in shadow (2x2 percentage-closer filtered). `slope` = tan of the angle
  /// between the surface normal and the light, for a slope-scaled bias.
  float visibility(const Vec3& p, float slope) const {
    if (size == 0) return 1.0f;
    const float fx = (p.dot(right) - x0) * inv_texel - 0.5f, fy = (p.dot(up) - y0) * inv_texel - 0.5f;
    const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
    if (ix < 0 || iy < 0 || ix + 1 >= size || iy + 1 >= size) return 1.0f;
    const float ax = fx - ix, ay = fy - iy;
    const float d = p.dot(dir) - (0.012f + texel * std::min(slope, 4.0f));  // bias against self-shadowing
    const float* row = depth.data() + static_cast<size_t>(iy) * size + ix;
    const float l00 = d <= row[0] ? 1.0f : 0.0f, l10 = d <= row[1] ? 1.0f : 0.0f;
    const float l01 = d <= row[size] ? 1.0f : 0.0f, l11 = d <= row[size + 1] ? 1.0f : 0.0f;
    return (1 - ay) * ((1 - ax) * l00 + ax * l10) + ay * ((1 - ax) * l01 + ax * l11);
  }
  float inv_texel = 50.0f;
};

/// The sun's visibility on the floor, precomputed (the scene is static): most pixels are
/// floor, and one bilinear byte lookup is far cheaper than a shadow-map PCF per pixel.
struct FloorLightMap {
  float x0 = 0, z0 = 0, inv_texel = 100.0f;
  int nx = 0, nz = 0;
  std::vector<uint8_t> lit;  ///< 255 = lit
  float visibility(float x, float z) const {
    const float fx = (x - x0) * inv_texel - 0.5f, fz = (z - z0) * inv_texel - 0.5f;
    const int ix = static_cast<int>(fx), iz = static_cast<int>(fz);
    if (fx < 0 || fz < 0 || ix + 1 >= nx || iz + 1 >= nz) return 1.0f;
    const float ax = fx - ix, az = fz - iz;
    const uint8_t* r = lit.data() + static_cast<size_t>(iz) * nx + ix;
    return ((1 - az) * ((1 - ax) * r[0] + ax * r[1]) + az * ((1 - ax) * r[nx] + ax * r[nx + 1])) * (1.0f / 255.0f);
  }
};

class Scene {
 public:
  std::vector<Mesh> meshes;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  Vec3 room_min, room_max;
  int floor_material = 0, wall_material = 0, ceiling_material = 0;
  int bag_count = 0;
  Vec3 lamp_pos{0, 2.5f, 2};
  ShadowMap shadow;
  FloorLightMap floor_light;

  int addMaterial(const Material& m) {
    materials.push_back(m);
    return static_cast<int>(materials.size()) - 1;
  }
  int addTexture(Texture t) {
    if ((t.width & (t.width - 1)) || (t.height & (t.height - 1)) || t.width <= 0 || t.height <= 0)
      throw std::logic_error("texture sizes must be powers of two");
    t.finalize();
    t.texels.clear();
    t.texels.shrink_to_fit();
    textures.push_back(std::move(t));
    return static_cast<int>(textures.size()) - 1;
  }
  void buildShadowMap(const Vec3& dir, int size);
};

/// Precomputes Scene::floor_light from the shadow map (generator.cpp).
void buildFloorLightMap(Scene& scene);

/// Builds the scene of a spec (scene_builder.cpp).
std::unique_ptr<Scene> buildScene(const SequenceSpec& spec, uint64_t seed);

/// Camera pose of frame `index`: rotation world-from-camera (camera x right, y down,
/// z forward) and eye position.
void cameraPose(const SequenceSpec& spec, uint64_t seed, int index, Mat3& r_wc, Vec3& t_wc);

/// Procedural textures (textures.cpp).
Texture carpetTexture(uint64_t seed);
Texture plasterTexture(uint64_t seed);
Texture fabricTexture(uint64_t seed);
Texture woodTexture(uint64_t seed);
Texture cardboardTexture(uint64_t seed);
Texture posterTexture(uint64_t seed);
Texture screenTexture(uint64_t seed);
Texture keyboardTexture();
Texture ceilingTileTexture();
Texture umbrellaTexture();
/// The albedo of a backpack's body over its (u around, v top-down) parametrisation.
Texture backpackTexture(const BagSpec& bag, const cv::Mat& photo, uint64_t seed);
/// A pocket / flap / strap texture in `colour` with a zipper or webbing.
Texture pocketTexture(const Vec3& colour, const Vec3& zip_colour, uint64_t seed);
Texture webbingTexture(const Vec3& colour);

}  // namespace rgbd::synth

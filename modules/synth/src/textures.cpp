// Procedural textures, built once per scene. Modulation textures hover around
// 1 and are multiplied by the material's colour; albedo textures (posters,
// screens, backpacks) carry their own colours with a white material.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "random.hpp"
#include "scene.hpp"

namespace rgbd::synth {
namespace {

float hash2(int x, int y, uint64_t seed) {
  const uint64_t h = splitmix64(seed ^ (static_cast<uint64_t>(static_cast<uint32_t>(x)) << 32) ^
                                static_cast<uint32_t>(y));
  return static_cast<float>(h >> 40) / static_cast<float>(1 << 24);
}

/// Periodic value noise in [0,1) with period `period` lattice cells.
float valueNoise(float x, float y, int period, uint64_t seed) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const float fx = x - x0, fy = y - y0;
  const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  auto at = [&](int i, int j) { return hash2(((i % period) + period) % period, ((j % period) + period) % period, seed); };
  const float a = at(x0, y0), b = at(x0 + 1, y0), c = at(x0, y0 + 1), d = at(x0 + 1, y0 + 1);
  return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}

/// Fractal noise over a texture of size n, tiling: base cells per side, octaves.
float fbm(float u, float v, int cells, int octaves, uint64_t seed) {
  float sum = 0, amp = 0.5f, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    const int c = cells << o;
    sum += amp * valueNoise(u * c, v * c, c, seed + o);
    norm += amp;
    amp *= 0.5f;
  }
  return sum / norm;
}

Texture make(int w, int h) {
  Texture t;
  t.width = w;
  t.height = h;
  t.texels.assign(static_cast<size_t>(w) * h, Vec3(1, 1, 1));
  return t;
}

void fillRect(Texture& t, float u0, float v0, float u1, float v1, const Vec3& c) {
  const int x0 = std::max(0, static_cast<int>(u0 * t.width)), x1 = std::min(t.width, static_cast<int>(u1 * t.width));
  const int y0 = std::max(0, static_cast<int>(v0 * t.height)), y1 = std::min(t.height, static_cast<int>(v1 * t.height));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) t.texels[static_cast<size_t>(y) * t.width + x] = c;
}

}  // namespace

Texture carpetTexture(uint64_t seed) {
  Texture t = make(128, 128);  // small enough to stay in cache: the floor is most of the image
  Rng rng(seed);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const float u = x / 128.0f, v = y / 128.0f;
      const float blot = fbm(u, v, 4, 4, seed);
      const float speck = static_cast<float>(rng.uniform());
      const float g = 0.75f + 0.35f * blot + 0.25f * (speck - 0.5f);
      t.texels[y * 128 + x] = Vec3(g, g, g * (0.97f + 0.06f * speck));
    }
  return t;
}

Texture plasterTexture(uint64_t seed) {
  Texture t = make(128, 128);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const float g = 0.94f + 0.10f * fbm(x / 128.0f, y / 128.0f, 4, 3, seed);
      t.texels[y * 128 + x] = Vec3(g, g, g);
    }
  return t;
}

Texture fabricTexture(uint64_t seed) {
  Texture t = make(128, 128);
  Rng rng(seed);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const float weave = 0.5f + 0.5f * std::sin(x * 1.6f) * std::sin(y * 1.6f);
      const float g = 0.85f + 0.15f * weave + 0.12f * (static_cast<float>(rng.uniform()) - 0.5f) +
                      0.15f * (fbm(x / 128.0f, y / 128.0f, 2, 3, seed) - 0.5f);
      t.texels[y * 128 + x] = Vec3(g, g, g);
    }
  return t;
}

Texture woodTexture(uint64_t seed) {
  Texture t = make(256, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 256; ++x) {
      const float u = x / 256.0f, v = y / 64.0f;
      const float warp = fbm(u, v, 2, 3, seed) * 6.0f;
      const float ring = 0.5f + 0.5f * std::sin((v * 12.0f + warp) * 6.2832f);
      const float g = 0.82f + 0.22f * ring * ring + 0.08f * fbm(u, v, 16, 2, seed + 9);
      t.texels[y * 256 + x] = Vec3(g, 0.97f * g, 0.93f * g);
    }
  return t;
}

Texture cardboardTexture(uint64_t seed) {
  Texture t = make(128, 128);
  Rng rng(seed);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      float g = 0.9f + 0.12f * fbm(x / 128.0f, y / 128.0f, 8, 2, seed) + 0.06f * static_cast<float>(rng.uniform());
      if (std::abs(x - 64) < 7) g *= 0.75f;  // packing tape
      t.texels[y * 128 + x] = Vec3(g, g, g);
    }
  return t;
}

Texture posterTexture(uint64_t seed) {
  // Bold shapes and text-like lines: the strong gradients of office walls.
  Texture t = make(128, 128);
  Rng rng(seed);
  const Vec3 bg(static_cast<float>(rng.uniform(0.5, 0.95)), static_cast<float>(rng.uniform(0.5, 0.95)),
                static_cast<float>(rng.uniform(0.5, 0.95)));
  fillRect(t, 0, 0, 1, 1, bg);
  const int shapes = rng.uniformInt(3, 7);
  for (int s = 0; s < shapes; ++s) {
    const Vec3 c(static_cast<float>(rng.uniform(0.02, 0.9)), static_cast<float>(rng.uniform(0.02, 0.9)),
                 static_cast<float>(rng.uniform(0.02, 0.9)));
    const float u0 = static_cast<float>(rng.uniform(0, 0.8)), v0 = static_cast<float>(rng.uniform(0, 0.8));
    if (rng.chance(0.5)) {
      fillRect(t, u0, v0, u0 + static_cast<float>(rng.uniform(0.1, 0.5)), v0 + static_cast<float>(rng.uniform(0.1, 0.4)), c);
    } else {
      const float r = static_cast<float>(rng.uniform(0.08, 0.25));
      for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) {
          const float du = x / 128.0f - u0, dv = y / 128.0f - v0;
          if (du * du + dv * dv < r * r) t.texels[y * t.width + x] = c;
        }
    }
  }
  for (int line = 0; line < 6; ++line) {
    const float v = 0.7f + line * 0.045f;
    fillRect(t, 0.1f, v, static_cast<float>(rng.uniform(0.4, 0.9)), v + 0.018f, Vec3(0.03f, 0.03f, 0.03f));
  }
  // A frame.
  fillRect(t, 0, 0, 1, 0.03f, Vec3(0.05f, 0.05f, 0.05f));
  fillRect(t, 0, 0.97f, 1, 1, Vec3(0.05f, 0.05f, 0.05f));
  fillRect(t, 0, 0, 0.03f, 1, Vec3(0.05f, 0.05f, 0.05f));
  fillRect(t, 0.97f, 0, 1, 1, Vec3(0.05f, 0.05f, 0.05f));
  return t;
}

Texture screenTexture(uint64_t seed) {
  Texture t = make(128, 64);
  Rng rng(seed);
  fillRect(t, 0, 0, 1, 1, Vec3(0.02f, 0.02f, 0.03f));
  if (rng.chance(0.3)) return t;  // switched off
  fillRect(t, 0.04f, 0.05f, 0.96f, 0.95f, Vec3(0.35f, 0.45f, 0.6f));
  for (int w = 0; w < 3; ++w) {
    const float u0 = static_cast<float>(rng.uniform(0.05, 0.5)), v0 = static_cast<float>(rng.uniform(0.08, 0.5));
    fillRect(t, u0, v0, u0 + 0.4f, v0 + 0.4f, Vec3(0.85f, 0.85f, 0.85f));
    fillRect(t, u0, v0, u0 + 0.4f, v0 + 0.05f, Vec3(0.1f, 0.2f, 0.5f));
    for (int l = 0; l < 5; ++l)
      fillRect(t, u0 + 0.03f, v0 + 0.09f + l * 0.06f, u0 + static_cast<float>(rng.uniform(0.15, 0.37)),
               v0 + 0.11f + l * 0.06f, Vec3(0.1f, 0.1f, 0.1f));
  }
  return t;
}

Texture keyboardTexture() {
  Texture t = make(128, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 128; ++x) {
      const bool gap = (x % 6 == 0) || (y % 6 == 0) || y > 29;
      const float g = gap ? 0.4f : 1.0f;
      t.texels[y * 128 + x] = Vec3(g, g, g);
    }
  return t;
}

Texture ceilingTileTexture() {
  Texture t = make(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool grid = x < 2 || y < 2;
      const float g = grid ? 0.7f : 1.0f;
      t.texels[y * 64 + x] = Vec3(g, g, g);
    }
  return t;
}

Texture umbrellaTexture() {
  // Eight gores with seams: shading varies across each panel.
  Texture t = make(256, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 256; ++x) {
      const float f = std::fmod(x / 32.0f, 1.0f);
      const float g = (f < 0.04f) ? 0.5f : 0.9f + 0.2f * std::sin(f * 3.1416f);
      t.texels[y * 256 + x] = Vec3(g, g, g);
    }
  return t;
}

Texture webbingTexture(const Vec3& colour) {
  Texture t = make(16, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 16; ++x) {
      const float rib = (x % 4 == 0) ? 0.7f : 1.0f;
      const float stitch = (x == 1 || x == 14) && (y % 4 < 2) ? 1.6f : 1.0f;
      t.texels[y * 16 + x] = colour * rib * stitch;
    }
  return t;
}

Texture pocketTexture(const Vec3& colour, const Vec3& zip, uint64_t seed) {
  // v runs top (0) to bottom (1), u around; the front of the pocket is near u = 0.25.
  Texture t = make(256, 128);
  Rng rng(seed);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 256; ++x) {
      const float n = 0.88f + 0.2f * fbm(x / 256.0f, y / 128.0f, 16, 2, seed) +
                      0.08f * (static_cast<float>(rng.uniform()) - 0.5f);
      Vec3 c = colour * n;
      // Zipper across the pocket's front, a third from its top.
      const float v = y / 128.0f, u = x / 256.0f;
      if (std::abs(v - 0.3f) < 0.025f && u > 0.1f && u < 0.4f) c = (x % 3 == 0) ? zip * 0.4f : zip;
      if (std::abs(v - 0.3f) < 0.06f && std::abs(u - 0.33f) < 0.012f) c = Vec3(0.7f, 0.7f, 0.68f);  // pull tab
      t.texels[y * 256 + x] = c;
    }
  return t;
}

Texture backpackTexture(const BagSpec& bag, const cv::Mat& photo, uint64_t seed) {
  // u in [0,1) around the body (front centre at u = 0.25), v from the top (0) to the bottom (1).
  Texture t = make(512, 256);
  Rng rng(seed);
  const Vec3 zip = bag.accent * 0.6f + Vec3(0.02f, 0.02f, 0.02f);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 512; ++x) {
      const float u = x / 512.0f, v = y / 256.0f;
      const float weave = 0.5f + 0.5f * std::sin(x * 2.1f) * std::sin(y * 2.1f);
      const float n = 0.82f + 0.1f * weave + 0.22f * fbm(u, v, 8, 3, seed) +
                      0.06f * (static_cast<float>(rng.uniform()) - 0.5f);
      Vec3 c = (v > 0.86f ? bag.accent : bag.body) * n;  // reinforced bottom panel
      // Seams where the front panel meets the sides and the back.
      const float du = std::min(std::abs(u - 0.13f), std::abs(u - 0.37f));
      const float db = std::min(std::abs(u - 0.63f), std::abs(u - 0.87f));
      if (du < 0.004f || db < 0.004f || std::abs(v - 0.86f) < 0.006f) c *= 0.55f;
      // The main zipper: a U over the top of the front panel.
      const bool zip_side = du < 0.01f && v > 0.12f && v < 0.7f && std::abs(u - 0.13f) < 0.01f + 0.0f;
      const bool zip_top = std::abs(v - 0.12f) < 0.012f && u > 0.12f && u < 0.38f;
      const bool zip_side2 = std::abs(u - 0.37f) < 0.01f && v > 0.12f && v < 0.7f;
      if (zip_side || zip_top || zip_side2) c = ((x + y) % 3 == 0) ? zip * 0.4f : zip;
      t.texels[y * 512 + x] = c;
    }
  // A logo patch on the front.
  fillRect(t, 0.23f, 0.22f, 0.27f, 0.27f, Vec3(0.8f, 0.8f, 0.75f));
  if (bag.use_photo && !photo.empty()) {
    // The user's photo covers the front panel.
    cv::Mat small;
    const int x0 = static_cast<int>(0.13f * 512), x1 = static_cast<int>(0.37f * 512);
    const int y0 = static_cast<int>(0.05f * 256), y1 = static_cast<int>(0.95f * 256);
    cv::resize(photo, small, cv::Size(x1 - x0, y1 - y0), 0, 0, cv::INTER_AREA);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const cv::Vec3b p = small.at<cv::Vec3b>(y - y0, x - x0);
        auto lin = [](uint8_t s) { return std::pow(s / 255.0f, 2.2f); };
        t.texels[y * 512 + x] = Vec3(lin(p[0]), lin(p[1]), lin(p[2]));
      }
  }
  return t;
}

}  // namespace rgbd::synth

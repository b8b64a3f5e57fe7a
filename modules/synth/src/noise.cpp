
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "random.hpp"
#include "rgbd/synth/kinect_noise.hpp"

namespace rgbd::synth {
namespace {

/// Level v (0..255) plus offset o, clamped to 8 bits; in 16 bits so that loops vectorise 8 wide.
inline uint8_t addClamped(int16_t v, int8_t o) {
  const int16_t x = static_cast<int16_t>(v + o);
  return static_cast<uint8_t>(std::min<int16_t>(std::max<int16_t>(x, 0), 255));
}

/// In-place 3x3 binomial blur ([1 2 1] x [1 2 1] / 16, borders replicated) of a CV_8UC3 image,
/// a row at a time (rows 0, 1, ... in order), each blurred row getting per-byte offsets added
/// (the colour noise) in the same pass. Hand-written because cv::GaussianBlur measured ~10 ms
/// here on a frame fresh from the renderer. Vertical sums first, so the loops vectorise; the
/// row above is kept unblurred.
class Blur121 {
 public:
  explicit Blur121(cv::Mat& img) : img_(img), n_(img.cols * 3), above_(n_), sums_(n_) {}
  void row(int y, const int8_t* off) {
    uint8_t* b = img_.ptr<uint8_t>(y);
    const uint8_t* a = y > 0 ? above_.data() : b;
    const uint8_t* c = y + 1 < img_.rows ? img_.ptr<uint8_t>(y + 1) : b;
    uint16_t* s = sums_.data();
    for (int i = 0; i < n_; ++i) s[i] = static_cast<uint16_t>(a[i] + 2 * b[i] + c[i]);
    std::copy(b, b + n_, above_.begin());
    auto blurred = [&](int l, int i, int r) {
      return addClamped(static_cast<int16_t>(static_cast<uint16_t>(s[l] + 2 * s[i] + s[r] + 8) >> 4), off[i]);
    };
    auto border = [&](int i) { b[i] = blurred(i >= 3 ? i - 3 : i, i, i + 3 < n_ ? i + 3 : i); };
    for (int i = 0; i < std::min(3, n_); ++i) border(i);
    for (int i = 3; i < n_ - 3; ++i) b[i] = blurred(i - 3, i, i + 3);
    for (int i = std::max(3, n_ - 3); i < n_; ++i) border(i);
  }

 private:
  cv::Mat& img_;
  const int n_;
  std::vector<uint8_t> above_;
  std::vector<uint16_t> sums_;
};

/// Kinect depth in millimetres (0 = none) for a disparity: quantised to k * step, then range
/// checked. `table` holds exact(k) for the k that a depth in range can have. Small and passed
/// by value, so that sampleRow keeps its fields in registers.
struct DisparityToDepth {
  float fb, step, inv_step, zmin, zmax;
  const uint16_t* table = nullptr;
  unsigned table_size = 0;

  uint16_t exact(int k) const {
    const float q = static_cast<float>(k) * step;
    if (q <= 0) return 0;
    const float zn = fb / q;
    if (zn < zmin || zn > zmax) return 0;
    return static_cast<uint16_t>(zn * 1000.0f + 0.5f);
  }
  uint16_t operator()(float d) const {
    const int k = static_cast<int>(d * inv_step + 0.5f);
    const unsigned i = static_cast<unsigned>(k);  // k < 0 wraps past the table
    return i < table_size ? table[i] : exact(k);
  }
  /// exact(k) for k up to just past the nearest range (k <= fb / (zmin step)).
  std::vector<uint16_t> tabulate() const {
    const double k_end = static_cast<double>(fb) / (static_cast<double>(zmin) * step) + 2.0;
    std::vector<uint16_t> t(k_end > 0 ? static_cast<size_t>(std::min(k_end, 65536.0)) : 0);
    for (size_t k = 0; k < t.size(); ++k) t[k] = exact(static_cast<int>(k));
    return t;
  }
};

/// Per pixel of a depth row: 0 = no depth (none, or projector shadow), 1 = depth, 2 = depth at an edge.
enum PixelState : uint8_t { kNoDepth = 0, kDepth = 1, kEdge = 2 };

/// The part of applyDepth that consumes the random stream (one draw per pixel with depth):
/// edge dropout and disparity noise, for one row. Out of line so that its loop gets the
/// registers (inlined, applyDepth's row pointers took them).
[[gnu::noinline]] void sampleRow(const uint8_t* state, const float* disp, int w, const float* gauss, float sd,
                                 uint32_t drop_threshold, const DisparityToDepth depth_of, Rng& stream, uint16_t* o) {
  Rng rng = stream;  // a local copy stays in a register
#pragma GCC unroll 2  // the loop overhead is a tenth of this loop
  for (int u = 0; u < w; ++u) {
    uint16_t mm = 0;
    if (state[u] != kNoDepth) {
      const uint64_t bits = rng.next();
      // Kinect's block matching fails at depth discontinuities about half the time.
      if (state[u] == kDepth || static_cast<uint32_t>(bits & 0xffff) >= drop_threshold)
        mm = depth_of(disp[u] + sd * gauss[(bits >> 16) & 0xffff]);
    }
    o[u] = mm;
  }
  stream = rng;
}

/// The colour noise rule: level p plus noise x, rounded and clamped to 8 bits.
inline uint8_t noisyLevel(int p, float x) { return static_cast<uint8_t>(std::clamp(p + x + 0.5f, 0.0f, 255.0f)); }

/// Gaussian-table index of channel c's sample in one random draw.
inline uint32_t channelSample(uint64_t bits, int c) { return (bits >> (16 * c)) & 0xffff; }

/// Marks a gaussian-table entry whose noise must go through noisyLevel itself.
constexpr int8_t kExactNoise = -128;

/// Per gaussian-table entry g, the integer offset o with noisyLevel(p, s * g) ==
/// clamp(p + o, 0, 255) for every level p, or kExactNoise where none exists (or |o| > 100).
/// o = floor(x + 0.5) unless the float rounding of p + x + 0.5 (< 4e-5 below 512) can decide,
/// which it only can when x + 0.5 is near an integer: those entries are checked level by level.
/// Built once per thread and sigma.
const std::vector<int8_t>& noiseOffsets(float s) {
  thread_local float built_for = std::numeric_limits<float>::quiet_NaN();
  thread_local std::vector<int8_t> off(65536);
  if (built_for == s) return off;
  const float* gauss = gaussianTableData();
  for (size_t i = 0; i < off.size(); ++i) {
    const float x = s * gauss[i];
    const double t = static_cast<double>(x) + 0.5, f = std::floor(t);
    off[i] = std::fabs(f) <= 100 ? static_cast<int8_t>(f) : kExactNoise;
    if (off[i] != kExactNoise && std::min(t - f, f + 1 - t) < 1e-4)
      for (int p = 0; p < 256; ++p)
        if (noisyLevel(p, x) != std::clamp(p + off[i], 0, 255)) {
          off[i] = kExactNoise;
          break;
        }
  }
  built_for = s;
  return off;
}

}  // namespace

double KinectNoiseSpec::sigmaAt(double z) const {
  const double fb = baseline_m * ir_focal_px;
  const double sd = std::sqrt(sigma_disparity_px * sigma_disparity_px +
                              disparity_step_px * disparity_step_px / 12.0);
  return z * z / fb * sd;
}

namespace {

// Noise off: the ideal depth rounded to millimetres (0 = none or beyond the format's 65 m).
cv::Mat idealDepthMm(const cv::Mat& depth_m) {
  cv::Mat out(depth_m.rows, depth_m.cols, CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* z = depth_m.ptr<float>(v);
    uint16_t* o = out.ptr<uint16_t>(v);
    for (int u = 0; u < depth_m.cols; ++u)
      if (z[u] > 0 && std::isfinite(z[u]) && z[u] < 65.0f) o[u] = static_cast<uint16_t>(std::lround(z[u] * 1000.0f));
  }
  return out;
}

}  // namespace

cv::Mat KinectNoiseModel::applyDepth(const cv::Mat& depth_m, uint64_t seed) const {
  if (depth_m.type() != CV_32FC1) throw std::invalid_argument("applyDepth: depth must be CV_32FC1 metres");
  if (!spec_.enabled) return idealDepthMm(depth_m);
  const int w = depth_m.cols, h = depth_m.rows;
  cv::Mat out(h, w, CV_16UC1);  // every pixel is written below
  const float fb = static_cast<float>(spec_.baseline_m * spec_.ir_focal_px);
  const int dx = spec_.misregistration_dx, dy = spec_.misregistration_dy;
  Rng rng(seed);
  const float* gauss = gaussianTableData();
  const float inv_step = static_cast<float>(1.0 / spec_.disparity_step_px);
  const float step = static_cast<float>(spec_.disparity_step_px);
  const float sd = static_cast<float>(spec_.sigma_disparity_px);
  const float jump = static_cast<float>(spec_.edge_jump_m);
  const float zmin = static_cast<float>(spec_.min_range_m), zmax = static_cast<float>(spec_.max_range_m);
  const uint32_t drop_threshold = static_cast<uint32_t>(std::clamp(spec_.edge_dropout, 0.0, 1.0) * 65535.0);

  DisparityToDepth depth_of{fb, step, inv_step, zmin, zmax};
  const std::vector<uint16_t> mm_table = depth_of.tabulate();
  depth_of.table = mm_table.data();
  depth_of.table_size = static_cast<unsigned>(mm_table.size());

  // Rows v-1, v, v+1 of the ideal depth as the depth camera sees it (shifted: misregistration),
  // padded by one pixel of "no depth" (also above and below) so the neighbour tests need no
  // bounds checks. No depth is NaN here: a comparison with it is false, so a missing
  // neighbour is no edge without a test of its own.
  constexpr float kNone = std::numeric_limits<float>::quiet_NaN();
  const int pw = w + 2;
  std::vector<float> rows(static_cast<size_t>(pw) * 3);
  float* up = rows.data() + 1;
  float* mid = up + pw;
  float* down = mid + pw;
  auto load = [&](int v, float* dst) {
    std::fill(dst - 1, dst + w + 1, kNone);
    const int sv = v - dy;
    if (v < 0 || v >= h || sv < 0 || sv >= h) return;
    const float* src = depth_m.ptr<float>(sv);
    const int u0 = std::max(0, dx), u1 = std::min(w, w + dx);
    for (int u = u0; u < u1; ++u) {
      const float z = src[u - dx];
      dst[u] = (z > 0) & std::isfinite(z) ? z : kNone;
    }
  };
  load(-1, up);
  load(0, mid);
  std::vector<float> disp(static_cast<size_t>(w));
  // The projector-shadow bound: no shadow where it stays this low (the last pixel, or no shadows).
  std::vector<float> shadow_bound(static_cast<size_t>(w), -1e9f);
  std::vector<uint8_t> state(static_cast<size_t>(w));
  for (int v = 0; v < h; ++v) {
    load(v + 1, down);
    const float* z = mid;
    for (int u = 0; u < w; ++u) disp[u] = fb / (z[u] > 0 ? z[u] : INFINITY);  // 0 where no depth
    // Projector shadow: the pixel is hidden from the projector when a nearer pixel k to its
    // right has a disparity larger by at least k (the projector sits to the camera's side).
    // This serial scan only keeps the running bound; the test is in the vectorised pass below.
    if (spec_.projector_shadow) {
      float m = -1e9f;
#pragma GCC unroll 4  // serial anyway: save the loop overhead
      for (int u = w - 2; u >= 0; --u) shadow_bound[u] = m = std::max(m, disp[u + 1]) - 1.0f;
    }
    // Depth discontinuities (a neighbour nearer or farther by more than jump * z) and the
    // state; integer & + rather than && ?: so that the loop vectorises.
    for (int u = 0; u < w; ++u) {
      const float zc = z[u];
      float step_max = -INFINITY;  // std::max(a, NaN) is a: neighbours without depth are skipped
      for (const float n : {z[u - 1], z[u + 1], up[u], down[u]}) step_max = std::max(step_max, std::fabs(n - zc));
      const int edge = step_max > jump * zc;
      const int lit = int(disp[u] > 0) & int(!(shadow_bound[u] > disp[u] + 0.5f));
      state[u] = static_cast<uint8_t>(lit + (lit & edge));  // kDepth or kEdge
    }
    sampleRow(state.data(), disp.data(), w, gauss, sd, drop_threshold, depth_of, rng, out.ptr<uint16_t>(v));
    std::swap(up, mid);
    std::swap(mid, down);
  }
  return out;
}

void KinectNoiseModel::applyColor(cv::Mat& color, uint64_t seed) const {
  if (color.type() != CV_8UC3) throw std::invalid_argument("applyColor: colour must be CV_8UC3");
  const bool noise = spec_.color_sigma > 0;
  if (!spec_.enabled || !(noise || spec_.color_blur)) return;
  Rng rng(seed ^ 0x9e3779b97f4a7c15ULL);
  const float s = static_cast<float>(spec_.color_sigma);
  const float* gauss = gaussianTableData();
  const int8_t* offsets = noise ? noiseOffsets(s).data() : nullptr;
  const int n = color.cols * 3;
  std::vector<int8_t> row_offsets(static_cast<size_t>(n), 0);
  int8_t* off = row_offsets.data();
  Blur121 blur(color);
  for (int v = 0; v < color.rows; ++v) {
    uint8_t* p = color.ptr<uint8_t>(v);
    // The random draws (one per pixel, 16 bits a channel) are serial; adding them is not.
    const Rng row_start = rng;
    if (noise)
      for (int i = 0; i < n; i += 3) {
        const uint64_t bits = rng.next();
        for (int c = 0; c < 3; ++c) off[i + c] = offsets[channelSample(bits, c)];
      }
    // Rare (never at sigma 2.5): samples whose offset depends on the level. They get 0 here,
    // then the exact rule on the blurred level; the row's draws are repeated to find them.
    const bool exact = noise && std::memchr(off, kExactNoise, n);
    if (exact) std::replace(off, off + n, kExactNoise, int8_t{0});
    if (spec_.color_blur)
      blur.row(v, off);
    else
      for (int i = 0; i < n; ++i) p[i] = addClamped(p[i], off[i]);
    if (exact) {
      Rng again = row_start;
      for (int i = 0; i < n; i += 3) {
        const uint64_t bits = again.next();
        for (int c = 0; c < 3; ++c) {
          const uint32_t g = channelSample(bits, c);
          if (offsets[g] == kExactNoise) p[i + c] = noisyLevel(p[i + c], s * gauss[g]);
        }
      }
    }
  }
}

}  // namespace rgbd::synth

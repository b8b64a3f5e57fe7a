#include "rgbd/hog_detector/hog.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RGBD_HOG_X86 1
#endif

namespace rgbd::hog {

BlockGrid::BlockGrid(int cols, int rows)
    : cols_(std::max(cols, 0)), rows_(std::max(rows, 0)),
      values_(static_cast<size_t>(cols_) * rows_ * kBlockLength, 0.0f) {}

void BlockGrid::finish() {
  integral_.assign(static_cast<size_t>(rows_ + 1) * (cols_ + 1), 0.0);
  const int stride = cols_ + 1;
  for (int by = 0; by < rows_; ++by) {
    double row_sum = 0.0;
    for (int bx = 0; bx < cols_; ++bx) {
      const float* b = block(bx, by);
      double s = 0.0;
      for (int i = 0; i < kBlockLength; ++i) s += b[i];
      row_sum += s;
      integral_[(by + 1) * stride + bx + 1] = integral_[by * stride + bx + 1] + row_sum;
    }
  }
}

double BlockGrid::sum(int bx, int by, int wb, int hb) const {
  const int stride = cols_ + 1;
  return integral_[(by + hb) * stride + bx + wb] - integral_[by * stride + bx + wb] -
         integral_[(by + hb) * stride + bx] + integral_[by * stride + bx];
}

std::vector<float> BlockGrid::windowDescriptor(int bx, int by, int wb, int hb) const {
  if (bx < 0 || by < 0 || bx + wb > cols_ || by + hb > rows_)
    throw std::out_of_range("HOG window outside the block grid");
  std::vector<float> out;
  out.reserve(static_cast<size_t>(wb) * hb * kBlockLength);
  for (int x = 0; x < wb; ++x)
    for (int y = 0; y < hb; ++y) {
      const float* b = block(bx + x, by + y);
      out.insert(out.end(), b, b + kBlockLength);
    }
  return out;
}

namespace {

int reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

// The votes of one pixel row, as OpenCV's computeGradient makes them: two
// magnitude shares and their bins (linear interpolation between bin centres).
class GradientRows {
 public:
  GradientRows(const cv::Mat& image, const cv::Mat& mask) : image_(image), mask_(mask) {
    w_ = image.cols;
    h_ = image.rows;
    cn_ = image.channels();
    for (auto& plane : planes_) plane.assign(static_cast<size_t>(3) * (w_ + 2), 0.0f);
    dx_.create(1, w_, CV_32F);
    dy_.create(1, w_, CV_32F);
    mag_.create(1, w_, CV_32F);
    angle_.create(1, w_, CV_32F);
    m0.resize(w_);
    m1.resize(w_);
    h0.resize(w_);
    h1.resize(w_);
  }

  /// Computes row y into m0, m1, h0, h1: derivatives, their magnitude and angle, the votes.
  void compute(int y) {
    const float* prev[3];
    const float* cur[3];
    const float* next[3];
    planesOf(reflect101(y - 1, h_), prev);
    planesOf(y, cur);
    planesOf(reflect101(y + 1, h_), next);
    if (cn_ == 1) {
      greyDerivatives(prev, cur, next);
    } else {
      colourDerivatives(prev, cur, next);
    }
    cv::cartToPolar(dx_, dy_, mag_, angle_, false);
    binVotes();
    if (!mask_.empty()) {
      const uint8_t* pmask = mask_.ptr<uint8_t>(y);
      for (int x = 0; x < w_; ++x)
        if (pmask[x] == 0) m0[x] = m1[x] = 0.0f;
    }
  }

  std::vector<float> m0, m1;
  std::vector<uint8_t> h0, h1;

 private:
  // Central differences of the one channel into dx_, dy_ (rows padded by one pixel each side).
  void greyDerivatives(const float* const prev[3], const float* const cur[3], const float* const next[3]) {
    float* __restrict pdx = dx_.ptr<float>();
    float* __restrict pdy = dy_.ptr<float>();
    for (int x = 0; x < w_; ++x) {
      pdx[x] = cur[0][x + 2] - cur[0][x];
      pdy[x] = next[0][x + 1] - prev[0][x + 1];
    }
  }

  // Per pixel, the derivatives of the channel with the largest magnitude into dx_, dy_.
  void colourDerivatives(const float* const prev[3], const float* const cur[3], const float* const next[3]) {
    const int w = w_;
    float* __restrict pdx = dx_.ptr<float>();
    float* __restrict pdy = dy_.ptr<float>();
    // The channel with the largest magnitude. Ties are broken as OpenCV 4 does:
    // its SIMD body (groups of 4 pixels) prefers the lower channel, its scalar
    // tail (the last width % 4 pixels) the higher one.
    const int simd_end = w - w % 4;
    const float* __restrict c0 = cur[0];
    const float* __restrict c1 = cur[1];
    const float* __restrict c2 = cur[2];
    const float* __restrict p0 = prev[0];
    const float* __restrict p1 = prev[1];
    const float* __restrict p2 = prev[2];
    const float* __restrict n0 = next[0];
    const float* __restrict n1 = next[1];
    const float* __restrict n2 = next[2];
    int x = 0;
#ifdef RGBD_HOG_X86
    for (; x < simd_end; x += 4) {
      const __m128 dx0 = _mm_sub_ps(_mm_loadu_ps(c0 + x + 2), _mm_loadu_ps(c0 + x));
      const __m128 dy0 = _mm_sub_ps(_mm_loadu_ps(n0 + x + 1), _mm_loadu_ps(p0 + x + 1));
      const __m128 dx1 = _mm_sub_ps(_mm_loadu_ps(c1 + x + 2), _mm_loadu_ps(c1 + x));
      const __m128 dy1 = _mm_sub_ps(_mm_loadu_ps(n1 + x + 1), _mm_loadu_ps(p1 + x + 1));
      const __m128 dx2 = _mm_sub_ps(_mm_loadu_ps(c2 + x + 2), _mm_loadu_ps(c2 + x));
      const __m128 dy2 = _mm_sub_ps(_mm_loadu_ps(n2 + x + 1), _mm_loadu_ps(p2 + x + 1));
      const __m128 q0 = _mm_add_ps(_mm_mul_ps(dx0, dx0), _mm_mul_ps(dy0, dy0));
      const __m128 q1 = _mm_add_ps(_mm_mul_ps(dx1, dx1), _mm_mul_ps(dy1, dy1));
      const __m128 q2 = _mm_add_ps(_mm_mul_ps(dx2, dx2), _mm_mul_ps(dy2, dy2));
      const __m128 s2 = _mm_cmpgt_ps(q2, q1);
      const __m128 dxs = _mm_or_ps(_mm_and_ps(s2, dx2), _mm_andnot_ps(s2, dx1));
      const __m128 dys = _mm_or_ps(_mm_and_ps(s2, dy2), _mm_andnot_ps(s2, dy1));
      const __m128 sel = _mm_cmpgt_ps(_mm_max_ps(q2, q1), q0);
      _mm_storeu_ps(pdx + x, _mm_or_ps(_mm_and_ps(sel, dxs), _mm_andnot_ps(sel, dx0)));
      _mm_storeu_ps(pdy + x, _mm_or_ps(_mm_and_ps(sel, dys), _mm_andnot_ps(sel, dy0)));
    }
#endif
    for (; x < simd_end; ++x) {
      const float dx0 = c0[x + 2] - c0[x], dy0 = n0[x + 1] - p0[x + 1];
      const float dx1 = c1[x + 2] - c1[x], dy1 = n1[x + 1] - p1[x + 1];
      const float dx2 = c2[x + 2] - c2[x], dy2 = n2[x + 1] - p2[x + 1];
      const float q0 = dx0 * dx0 + dy0 * dy0, q1 = dx1 * dx1 + dy1 * dy1, q2 = dx2 * dx2 + dy2 * dy2;
      const bool s2 = q2 > q1;
      const float dxs = s2 ? dx2 : dx1, dys = s2 ? dy2 : dy1, qs = s2 ? q2 : q1;
      const bool s = qs > q0;
      pdx[x] = s ? dxs : dx0;
      pdy[x] = s ? dys : dy0;
    }
    for (int x = simd_end; x < w; ++x) {
      float bdx = cur[2][x + 2] - cur[2][x], bdy = next[2][x + 1] - prev[2][x + 1];
      float best = bdx * bdx + bdy * bdy;
      for (int c = 1; c >= 0; --c) {
        const float ddx = cur[c][x + 2] - cur[c][x], ddy = next[c][x + 1] - prev[c][x + 1];
        const float q = ddx * ddx + ddy * ddy;
        if (best < q) {
          bdx = ddx;
          bdy = ddy;
          best = q;
        }
      }
      pdx[x] = bdx;
      pdy[x] = bdy;
    }
  }

  // Magnitude and angle (mag_, angle_) into two shares and their bins, as OpenCV's computeGradient.
  void binVotes() {
    const int w = w_;
    const float* __restrict pm = mag_.ptr<float>();
    const float* __restrict pa = angle_.ptr<float>();
    float* __restrict o0 = m0.data();
    float* __restrict o1 = m1.data();
    uint8_t* __restrict b0 = h0.data();
    uint8_t* __restrict b1 = h1.data();
    const float angle_scale = static_cast<float>(kBins / CV_PI);
    int x = 0;
#ifdef RGBD_HOG_X86
    {
      const __m128 scale = _mm_set1_ps(angle_scale), half = _mm_set1_ps(0.5f), one = _mm_set1_ps(1.0f);
      const __m128 zero = _mm_setzero_ps();
      const __m128i bins = _mm_set1_epi32(kBins), ione = _mm_set1_epi32(1), below = _mm_set1_epi32(kBins - 1);
      for (; x + 4 <= w; x += 4) {
        __m128 a = _mm_sub_ps(_mm_mul_ps(_mm_loadu_ps(pa + x), scale), half);
        // floor for a >= -0.5: truncate, minus one where negative
        const __m128i hidx = _mm_add_epi32(_mm_cvttps_epi32(a), _mm_castps_si128(_mm_cmplt_ps(a, zero)));
        a = _mm_sub_ps(a, _mm_cvtepi32_ps(hidx));
        const __m128 m = _mm_loadu_ps(pm + x);
        _mm_storeu_ps(o0 + x, _mm_mul_ps(m, _mm_sub_ps(one, a)));
        _mm_storeu_ps(o1 + x, _mm_mul_ps(m, a));
        __m128i lo = _mm_add_epi32(hidx, _mm_and_si128(_mm_cmplt_epi32(hidx, _mm_setzero_si128()), bins));
        lo = _mm_sub_epi32(lo, _mm_and_si128(_mm_cmpgt_epi32(lo, below), bins));
        __m128i hi = _mm_add_epi32(lo, ione);
        hi = _mm_andnot_si128(_mm_cmpgt_epi32(hi, below), hi);
        alignas(16) int32_t l4[4], h4[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(l4), lo);
        _mm_store_si128(reinterpret_cast<__m128i*>(h4), hi);
        for (int k = 0; k < 4; ++k) {
          b0[x + k] = static_cast<uint8_t>(l4[k]);
          b1[x + k] = static_cast<uint8_t>(h4[k]);
        }
      }
    }
#endif
    for (; x < w; ++x) {
      // a >= -0.5, so floor(a) is -1 below zero, else the truncation.
      float a = pa[x] * angle_scale - 0.5f;
      const int hidx = a < 0.0f ? -1 : static_cast<int>(a);
      a -= static_cast<float>(hidx);
      o0[x] = pm[x] * (1.0f - a);
      o1[x] = pm[x] * a;
      const int lo = hidx < 0 ? hidx + kBins : (hidx >= kBins ? hidx - kBins : hidx);
      b0[x] = static_cast<uint8_t>(lo);
      b1[x] = static_cast<uint8_t>(lo + 1 < kBins ? lo + 1 : 0);
    }
  }

  // Rows as float planes padded by one reflected pixel each side; a ring of three rows.
  void planesOf(int y, const float* out[3]) {
    int slot = -1;
    for (int k = 0; k < 3; ++k)
      if (rows_[k] == y) slot = k;
    if (slot < 0) {
      slot = 0;
      for (int k = 1; k < 3; ++k)
        if (rows_[k] < rows_[slot]) slot = k;  // the oldest row (rows come in order)
      rows_[slot] = y;
      const uint8_t* src = image_.ptr<uint8_t>(y);
      const int w = w_, stride = w + 2;
      float* dst = planes_[slot].data();
      if (cn_ == 1) {
        for (int x = 0; x < w; ++x) dst[x + 1] = static_cast<float>(src[x]);
      } else {
        for (int x = 0; x < w; ++x) {
          dst[x + 1] = static_cast<float>(src[3 * x]);
          dst[stride + x + 1] = static_cast<float>(src[3 * x + 1]);
          dst[2 * stride + x + 1] = static_cast<float>(src[3 * x + 2]);
        }
      }
      for (int c = 0; c < cn_; ++c) {
        float* p = dst + c * stride;
        p[0] = p[1 + reflect101(-1, w)];
        p[w + 1] = p[1 + reflect101(w, w)];
      }
    }
    const int stride = w_ + 2;
    for (int c = 0; c < 3; ++c) out[c] = planes_[slot].data() + (c < cn_ ? c : 0) * stride;
  }

  const cv::Mat& image_;
  const cv::Mat& mask_;
  int w_ = 0, h_ = 0, cn_ = 1;
  std::vector<float> planes_[3];
  int rows_[3] = {-10, -10, -10};
  cv::Mat dx_, dy_, mag_, angle_;
};

void normalizeL2Hys(float* hist, float threshold) {
  float sum = 0.0f;
  for (int i = 0; i < kBlockLength; ++i) sum += hist[i] * hist[i];
  // OpenCV's regulariser (0.1 per element) keeps flat blocks near zero.
  float scale = 1.0f / (std::sqrt(sum) + kBlockLength * 0.1f);
  sum = 0.0f;
  for (int i = 0; i < kBlockLength; ++i) {
    hist[i] = std::min(hist[i] * scale, threshold);
    sum += hist[i] * hist[i];
  }
  scale = 1.0f / (std::sqrt(sum) + 1e-3f);
  for (int i = 0; i < kBlockLength; ++i) hist[i] *= scale;
}

}  // namespace

HogExtractor::HogExtractor(HogParams params) : params_(params) {
  // OpenCV's HOGCache::init: a Gaussian centred at (8, 8) and a bilinear split
  // between the block's cells (centres 4 and 12); a pixel outside the two
  // centres keeps only its share of the nearer cell.
  const float sigma = static_cast<float>(params_.win_sigma > 0 ? params_.win_sigma : (kBlockSize + kBlockSize) / 8.0);
  const float scale = 1.0f / (sigma * sigma * 2.0f);
  for (int t = 0; t < kBlockSize; ++t) {
    const float d = t - kBlockSize * 0.5f;
    const float gauss = std::exp(-d * d * scale);
    float f = (t + 0.5f) / kCellSize - 0.5f;
    const int c0 = cvFloor(f);
    f -= c0;
    float w[kBlockCells] = {0.0f, 0.0f};
    if (c0 >= 0) w[c0] = 1.0f - f;
    if (c0 + 1 < kBlockCells) w[c0 + 1] = f;
    for (int c = 0; c < kBlockCells; ++c) axis_weight_[c][t] = gauss * w[c];
  }
}

namespace {

// The OpenCV weighting (HogExtractor::Weighting::kOpenCv) of every used pixel row into the
// block grid (cols x rows blocks), then each block reordered to OpenCV's [cx][cy][bin] and
// normalised. axis_weight[c][t]: pixel t's weight for cell c along one axis of a block.
void opencvBlocks(GradientRows& g, const float (&axis_weight)[kBlockCells][kBlockSize], float l2hys_threshold,
                  int used_w, int used_h, BlockGrid& grid) {
  const int cols = grid.cols(), rows = grid.rows();
  // Separable: per pixel row, the votes of each block's 16 columns weighted for
  // cell column cx (rowsum[bx][cx][bin]); then that row added, weighted for cell
  // row cy, to the (up to two) block rows it belongs to. About 4x fewer
  // operations than weighting every block's 256 pixels, and vectorisable.
  constexpr int kRowLen = kBlockCells * kBins;  // 18 floats per block column
  std::vector<float> rowsum(static_cast<size_t>(cols) * kRowLen);
  struct Entry {
    int offset;  // into rowsum
    float weight;
  };
  std::vector<Entry> entries;
  std::vector<int> first(used_w + 1, 0);
  for (int x = 0; x < used_w; ++x) {
    first[x] = static_cast<int>(entries.size());
    for (int k = 0; k < 2; ++k) {
      const int bx = x / kCellSize - k;  // the block where x is in the first / second cell
      if (bx < 0 || bx >= cols) continue;
      const int t = x - bx * kCellSize;
      for (int cx = 0; cx < kBlockCells; ++cx)
        if (axis_weight[cx][t] != 0.0f) entries.push_back({bx * kRowLen + cx * kBins, axis_weight[cx][t]});
    }
  }
  first[used_w] = static_cast<int>(entries.size());
  // grid.block() holds [cy][cx][bin] while accumulating; reordered to OpenCV's [cx][cy][bin] below.
  for (int y = 0; y < used_h; ++y) {
    g.compute(y);
    std::fill(rowsum.begin(), rowsum.end(), 0.0f);
    for (int x = 0; x < used_w; ++x) {
      const float a0 = g.m0[x], a1 = g.m1[x];
      const int h0 = g.h0[x], h1 = g.h1[x];
      for (int e = first[x]; e < first[x + 1]; ++e) {
        float* hc = rowsum.data() + entries[e].offset;
        hc[h0] += a0 * entries[e].weight;
        hc[h1] += a1 * entries[e].weight;
      }
    }
    for (int k = 0; k < 2; ++k) {
      const int by = y / kCellSize - k;
      if (by < 0 || by >= rows) continue;
      const int i = y - by * kCellSize;
      for (int cy = 0; cy < kBlockCells; ++cy) {
        const float wy = axis_weight[cy][i];
        if (wy == 0.0f) continue;
        for (int bx = 0; bx < cols; ++bx) {
          float* dst = grid.block(bx, by) + cy * kRowLen;
          const float* src = rowsum.data() + bx * kRowLen;
          for (int j = 0; j < kRowLen; ++j) dst[j] += wy * src[j];
        }
      }
    }
  }
  float tmp[kBlockLength];
  for (int by = 0; by < rows; ++by)
    for (int bx = 0; bx < cols; ++bx) {
      float* hist = grid.block(bx, by);
      for (int cy = 0; cy < kBlockCells; ++cy)
        for (int cx = 0; cx < kBlockCells; ++cx)
          std::copy(hist + (cy * kBlockCells + cx) * kBins, hist + (cy * kBlockCells + cx + 1) * kBins,
                    tmp + (cx * kBlockCells + cy) * kBins);
      std::copy(tmp, tmp + kBlockLength, hist);
      normalizeL2Hys(hist, l2hys_threshold);
    }
}

// The cell-shared weighting: each pixel votes once into the cell grid (tent weights between
// cell centres); each block then copies its four cells and is normalised.
void cellSharedBlocks(GradientRows& g, float l2hys_threshold, int used_w, int used_h, BlockGrid& grid) {
  const int cols = grid.cols(), rows = grid.rows();
  // Cell grid with tent (bilinear) weights between cell centres, each pixel voting once.
  const int ccols = cols + 1, crows = rows + 1;
  std::vector<float> cells(static_cast<size_t>(ccols) * crows * kBins, 0.0f);
  struct Axis {
    int c0, c1;
    float w0, w1;
  };
  auto axis = [](int n_cells) {
    std::vector<Axis> out(static_cast<size_t>(n_cells) * kCellSize);
    for (int x = 0; x < n_cells * kCellSize; ++x) {
      float f = (x + 0.5f) / kCellSize - 0.5f;
      int c0 = cvFloor(f);
      f -= c0;
      Axis a{c0, c0 + 1, 1.0f - f, f};
      if (a.c0 < 0) { a.c0 = 0; a.w0 = 0.0f; }
      if (a.c1 >= n_cells) { a.c1 = n_cells - 1; a.w1 = 0.0f; }
      out[x] = a;
    }
    return out;
  };
  const std::vector<Axis> ax = axis(ccols), ay = axis(crows);
  for (int y = 0; y < used_h; ++y) {
    g.compute(y);
    const Axis& vy = ay[y];
    float* row0 = cells.data() + static_cast<size_t>(vy.c0) * ccols * kBins;
    float* row1 = cells.data() + static_cast<size_t>(vy.c1) * ccols * kBins;
    for (int x = 0; x < used_w; ++x) {
      const Axis& vx = ax[x];
      const float a0 = g.m0[x], a1 = g.m1[x];
      const int h0 = g.h0[x], h1 = g.h1[x];
      const float w00 = vx.w0 * vy.w0, w10 = vx.w1 * vy.w0, w01 = vx.w0 * vy.w1, w11 = vx.w1 * vy.w1;
      float* c00 = row0 + vx.c0 * kBins;
      float* c10 = row0 + vx.c1 * kBins;
      float* c01 = row1 + vx.c0 * kBins;
      float* c11 = row1 + vx.c1 * kBins;
      c00[h0] += a0 * w00; c00[h1] += a1 * w00;
      c10[h0] += a0 * w10; c10[h1] += a1 * w10;
      c01[h0] += a0 * w01; c01[h1] += a1 * w01;
      c11[h0] += a0 * w11; c11[h1] += a1 * w11;
    }
  }
  for (int by = 0; by < rows; ++by)
    for (int bx = 0; bx < cols; ++bx) {
      float* hist = grid.block(bx, by);
      for (int cx = 0; cx < kBlockCells; ++cx)
        for (int cy = 0; cy < kBlockCells; ++cy) {
          const float* src = cells.data() + (static_cast<size_t>(by + cy) * ccols + bx + cx) * kBins;
          std::copy(src, src + kBins, hist + (cx * kBlockCells + cy) * kBins);
        }
      normalizeL2Hys(hist, l2hys_threshold);
    }
}

}  // namespace

BlockGrid HogExtractor::compute(const cv::Mat& image, const cv::Mat& mask) const {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("HOG needs an 8-bit grey or 3-channel image");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != image.size()))
    throw std::invalid_argument("HOG mask must be CV_8UC1 of the image's size");
  if (image.cols < kBlockSize || image.rows < kBlockSize) return BlockGrid();
  const int cols = (image.cols - kBlockSize) / kCellSize + 1;
  const int rows = (image.rows - kBlockSize) / kCellSize + 1;
  BlockGrid grid(cols, rows);

  // Gradients use the whole image (a border pixel reflects, as in OpenCV) and
  // only ever read inside `image`, so a sub-matrix does not see its parent's pixels.
  GradientRows g(image, mask);
  const int used_w = (cols + 1) * kCellSize, used_h = (rows + 1) * kCellSize;

  if (params_.weighting == Weighting::kOpenCv) {
    opencvBlocks(g, axis_weight_, params_.l2hys_threshold, used_w, used_h, grid);
  } else {
    cellSharedBlocks(g, params_.l2hys_threshold, used_w, used_h, grid);
  }
  grid.finish();
  return grid;
}

namespace {

float sumOfMinimaScalar(const float* a, const float* b, size_t n) {
  float s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += std::min(a[i], b[i]);
    s1 += std::min(a[i + 1], b[i + 1]);
    s2 += std::min(a[i + 2], b[i + 2]);
    s3 += std::min(a[i + 3], b[i + 3]);
  }
  for (; i < n; ++i) s0 += std::min(a[i], b[i]);
  return (s0 + s1) + (s2 + s3);
}

#ifdef RGBD_HOG_X86
__attribute__((target("avx2"))) float sumOfMinimaAvx2(const float* a, const float* b, size_t n) {
  __m256 acc0 = _mm256_setzero_ps(), acc1 = _mm256_setzero_ps();
  size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    acc0 = _mm256_add_ps(acc0, _mm256_min_ps(_mm256_loadu_ps(a + i), _mm256_loadu_ps(b + i)));
    acc1 = _mm256_add_ps(acc1, _mm256_min_ps(_mm256_loadu_ps(a + i + 8), _mm256_loadu_ps(b + i + 8)));
  }
  acc0 = _mm256_add_ps(acc0, acc1);
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, acc0);
  float s = ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3])) + ((lanes[4] + lanes[5]) + (lanes[6] + lanes[7]));
  return s + sumOfMinimaScalar(a + i, b + i, n - i);
}
#endif

}  // namespace

float sumOfMinima(const float* a, const float* b, size_t n) {
#ifdef RGBD_HOG_X86
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return sumOfMinimaAvx2(a, b, n);
#endif
  return sumOfMinimaScalar(a, b, n);
}

float histogramIntersection(const float* h1, const float* h2, size_t n) {
  double s1 = 0, s2 = 0;
  for (size_t i = 0; i < n; ++i) {
    s1 += h1[i];
    s2 += h2[i];
  }
  if (s1 + s2 <= 0) return 0.0f;
  return static_cast<float>(2.0 * sumOfMinima(h1, h2, n) / (s1 + s2));
}

float histogramIntersection(const std::vector<float>& h1, const std::vector<float>& h2) {
  if (h1.size() != h2.size()) throw std::invalid_argument("histogramIntersection: sizes differ");
  return histogramIntersection(h1.data(), h2.data(), h1.size());
}

float windowIntersection(const BlockGrid& scene, int bx, int by, const BlockGrid& window, double window_sum) {
  const int wb = window.cols(), hb = window.rows();
  const size_t row_len = static_cast<size_t>(wb) * kBlockLength;
  float m = 0.0f;
  for (int r = 0; r < hb; ++r) m += sumOfMinima(scene.block(bx, by + r), window.block(0, r), row_len);
  const double denom = scene.sum(bx, by, wb, hb) + window_sum;
  return denom > 0 ? static_cast<float>(2.0 * m / denom) : 0.0f;
}

}  // namespace rgbd::hog

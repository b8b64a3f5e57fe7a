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

// Per pixel two votes: magnitude shares (mag) and bin indices (bins), as OpenCV's computeGradient.
struct Gradients {
  int width = 0, height = 0;
  std::vector<float> mag;
  std::vector<uint8_t> bins;
};

void computeGradients(const cv::Mat& image, const cv::Mat& mask, Gradients& g) {
  const int w = image.cols, h = image.rows, cn = image.channels();
  g.width = w;
  g.height = h;
  g.mag.resize(static_cast<size_t>(w) * h * 2);
  g.bins.resize(static_cast<size_t>(w) * h * 2);
  std::vector<int> xmap(w + 2);
  for (int x = -1; x <= w; ++x) xmap[x + 1] = reflect101(x, w) * cn;
  cv::Mat dx(1, w, CV_32F), dy(1, w, CV_32F), mag(1, w, CV_32F), angle(1, w, CV_32F);
  float* pdx = dx.ptr<float>();
  float* pdy = dy.ptr<float>();
  const float angle_scale = static_cast<float>(kBins / CV_PI);
  for (int y = 0; y < h; ++y) {
    const uint8_t* cur = image.ptr<uint8_t>(y);
    const uint8_t* prev = image.ptr<uint8_t>(reflect101(y - 1, h));
    const uint8_t* next = image.ptr<uint8_t>(reflect101(y + 1, h));
    if (cn == 1) {
      for (int x = 0; x < w; ++x) {
        pdx[x] = static_cast<float>(cur[xmap[x + 2]]) - static_cast<float>(cur[xmap[x]]);
        pdy[x] = static_cast<float>(next[x]) - static_cast<float>(prev[x]);
      }
    } else {
      // The channel with the largest magnitude. Ties are broken as OpenCV 4 does:
      // its SIMD body (groups of 4 pixels) prefers the lower channel, its scalar
      // tail (the last width % 4 pixels) the higher one.
      const int simd_end = w - w % 4;
      for (int x = 0; x < w; ++x) {
        const int x0 = xmap[x], x1 = xmap[x + 1], x2 = xmap[x + 2];
        float ddx[3], ddy[3], m[3];
        for (int c = 0; c < 3; ++c) {
          ddx[c] = static_cast<float>(cur[x2 + c]) - static_cast<float>(cur[x0 + c]);
          ddy[c] = static_cast<float>(next[x1 + c]) - static_cast<float>(prev[x1 + c]);
          m[c] = ddx[c] * ddx[c] + ddy[c] * ddy[c];
        }
        int best;
        if (x < simd_end) {
          const int c12 = m[2] > m[1] ? 2 : 1;
          best = std::max(m[2], m[1]) > m[0] ? c12 : 0;
        } else {
          best = 2;
          if (m[best] < m[1]) best = 1;
          if (m[best] < m[0]) best = 0;
        }
        pdx[x] = ddx[best];
        pdy[x] = ddy[best];
      }
    }
    cv::cartToPolar(dx, dy, mag, angle, false);
    const float* pm = mag.ptr<float>();
    const float* pa = angle.ptr<float>();
    const uint8_t* pmask = mask.empty() ? nullptr : mask.ptr<uint8_t>(y);
    float* gm = g.mag.data() + static_cast<size_t>(y) * w * 2;
    uint8_t* gb = g.bins.data() + static_cast<size_t>(y) * w * 2;
    for (int x = 0; x < w; ++x) {
      float a = pa[x] * angle_scale - 0.5f;
      int hidx = cvFloor(a);
      a -= static_cast<float>(hidx);
      const float m = (pmask && pmask[x] == 0) ? 0.0f : pm[x];
      gm[2 * x] = m * (1.0f - a);
      gm[2 * x + 1] = m * a;
      if (hidx < 0)
        hidx += kBins;
      else if (hidx >= kBins)
        hidx -= kBins;
      gb[2 * x] = static_cast<uint8_t>(hidx);
      ++hidx;
      gb[2 * x + 1] = static_cast<uint8_t>(hidx < kBins ? hidx : 0);
    }
  }
}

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
  // OpenCV's HOGCache::init: Gaussian centred at (8, 8), bilinear split between
  // the cells whose centres (4 and 12) bracket the pixel; enumerated x outer, y inner,
  // grouped by how many cells a pixel feeds.
  const float sigma = static_cast<float>(params_.win_sigma > 0 ? params_.win_sigma : (kBlockSize + kBlockSize) / 8.0);
  const float scale = 1.0f / (sigma * sigma * 2.0f);
  std::vector<PixelWeights> by_count[3];
  for (int j = 0; j < kBlockSize; ++j)
    for (int i = 0; i < kBlockSize; ++i) {
      const float di = i - kBlockSize * 0.5f, dj = j - kBlockSize * 0.5f;
      const float gauss = std::exp(-(di * di + dj * dj) * scale);
      float cx = (j + 0.5f) / kCellSize - 0.5f, cy = (i + 0.5f) / kCellSize - 0.5f;
      int x0 = cvFloor(cx), y0 = cvFloor(cy);
      cx -= x0;
      cy -= y0;
      // Each dimension: the cells in the block with their weights.
      int xs[2], ys[2];
      float wxs[2], wys[2];
      int nx = 0, ny = 0;
      if (x0 >= 0) { xs[nx] = x0; wxs[nx++] = 1.0f - cx; }
      if (x0 + 1 < kBlockCells) { xs[nx] = x0 + 1; wxs[nx++] = cx; }
      if (y0 >= 0) { ys[ny] = y0; wys[ny++] = 1.0f - cy; }
      if (y0 + 1 < kBlockCells) { ys[ny] = y0 + 1; wys[ny++] = cy; }
      PixelWeights p{};
      p.offset = i * kBlockSize + j;
      p.cells = nx * ny;
      int k = 0;
      for (int b = 0; b < ny; ++b)      // OpenCV: (x0,y0), (x1,y0), (x0,y1), (x1,y1)
        for (int a = 0; a < nx; ++a) {
          p.hist[k] = (xs[a] * kBlockCells + ys[b]) * kBins;
          p.weight[k] = wxs[a] * wys[b] * gauss;
          ++k;
        }
      by_count[p.cells == 1 ? 0 : p.cells == 2 ? 1 : 2].push_back(p);
    }
  for (auto& v : by_count) pixel_weights_.insert(pixel_weights_.end(), v.begin(), v.end());
}

BlockGrid HogExtractor::compute(const cv::Mat& image, const cv::Mat& mask) const {
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw std::invalid_argument("HOG needs an 8-bit grey or 3-channel image");
  if (!mask.empty() && (mask.type() != CV_8UC1 || mask.size() != image.size()))
    throw std::invalid_argument("HOG mask must be CV_8UC1 of the image's size");
  if (image.cols < kBlockSize || image.rows < kBlockSize) return BlockGrid();
  const int cols = (image.cols - kBlockSize) / kCellSize + 1;
  const int rows = (image.rows - kBlockSize) / kCellSize + 1;
  BlockGrid grid(cols, rows);

  // Gradients of the whole image (a border pixel reflects, as in OpenCV); only ever
  // reads inside `image`, so a sub-matrix does not see its parent's pixels.
  Gradients g;
  computeGradients(image, mask, g);
  const int w = g.width;
  const float* mag = g.mag.data();
  const uint8_t* bins = g.bins.data();

  if (params_.weighting == Weighting::kOpenCv) {
    struct Resolved {
      int pixel;
      int cells;
      int hist[4];
      float weight[4];
    };
    std::vector<Resolved> rw(pixel_weights_.size());
    for (size_t k = 0; k < pixel_weights_.size(); ++k) {
      const PixelWeights& p = pixel_weights_[k];
      rw[k].pixel = (p.offset / kBlockSize) * w + p.offset % kBlockSize;
      rw[k].cells = p.cells;
      std::copy(p.hist, p.hist + 4, rw[k].hist);
      std::copy(p.weight, p.weight + 4, rw[k].weight);
    }
    for (int by = 0; by < rows; ++by)
      for (int bx = 0; bx < cols; ++bx) {
        float* hist = grid.block(bx, by);
        const int base = by * kCellSize * w + bx * kCellSize;
        for (const Resolved& r : rw) {
          const int p = base + r.pixel;
          const float a0 = mag[2 * p], a1 = mag[2 * p + 1];
          const int h0 = bins[2 * p], h1 = bins[2 * p + 1];
          for (int c = 0; c < r.cells; ++c) {
            float* hc = hist + r.hist[c];
            const float wt = r.weight[c];
            const float t0 = hc[h0] + a0 * wt;
            const float t1 = hc[h1] + a1 * wt;
            hc[h0] = t0;
            hc[h1] = t1;
          }
        }
        normalizeL2Hys(hist, params_.l2hys_threshold);
      }
  } else {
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
    for (int y = 0; y < crows * kCellSize; ++y) {
      const Axis& vy = ay[y];
      float* row0 = cells.data() + static_cast<size_t>(vy.c0) * ccols * kBins;
      float* row1 = cells.data() + static_cast<size_t>(vy.c1) * ccols * kBins;
      const float* m = mag + static_cast<size_t>(y) * w * 2;
      const uint8_t* b = bins + static_cast<size_t>(y) * w * 2;
      for (int x = 0; x < ccols * kCellSize; ++x) {
        const Axis& vx = ax[x];
        const float a0 = m[2 * x], a1 = m[2 * x + 1];
        const int h0 = b[2 * x], h1 = b[2 * x + 1];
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
        normalizeL2Hys(hist, params_.l2hys_threshold);
      }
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

#include "rgbd/hog_detector/hog.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "gradient_rows.hpp"

namespace rgbd::hog {

using detail::GradientRows;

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

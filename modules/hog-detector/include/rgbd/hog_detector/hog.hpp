#pragma once
// HOG after Dalal and Triggs without gamma correction (report section 3.3):
// [-1 0 1] gradients (per pixel the colour channel of largest magnitude),
// 9 unsigned orientation bins over 0-180 degrees with linear interpolation
// between neighbouring bins, 8x8-pixel cells, 2x2-cell blocks at a one-cell
// stride, L2-Hys (normalise, clip at 0.2, renormalise).
//
// The blocks of an image are computed once (a BlockGrid); a window of
// w x h cells at cell (cx, cy) is the (w-1) x (h-1) blocks starting at block
// (cx, cy), so sliding windows in cell steps never goes back to the pixels.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace rgbd::hog {

inline constexpr int kCellSize = 8;                       ///< pixels
inline constexpr int kBlockCells = 2;                     ///< cells per block side
inline constexpr int kBlockSize = kCellSize * kBlockCells;  ///< pixels
inline constexpr int kBins = 9;                           ///< unsigned, 20 degrees each
inline constexpr int kBlockLength = kBins * kBlockCells * kBlockCells;  ///< 36 floats

/// How a pixel's vote is spread over the cells of a block.
enum class Weighting {
  /// As cv::HOGDescriptor (winSigma = 4, gammaCorrection = false): each block
  /// re-weights its 16x16 pixels by a Gaussian (sigma 4 px) and splits every vote
  /// bilinearly between the block's cells. Agrees with OpenCV to float rounding.
  kOpenCv,
  /// Every pixel votes once, bilinearly into its 4 nearest cells, no Gaussian;
  /// blocks share the cells. About 4x less work per image; differs from OpenCV
  /// at the block borders (see test/detector/hog_test.cpp for the agreement).
  kCellShared,
};

struct HogParams {
  Weighting weighting = Weighting::kOpenCv;
  float l2hys_threshold = 0.2f;  ///< clipping value of L2-Hys
  double win_sigma = 4.0;        ///< kOpenCv only: Gaussian sigma in pixels (OpenCV's default for 16x16 blocks)
};

/// The normalised blocks of one image: block (bx, by) covers pixels
/// [8 bx, 8 bx + 16) x [8 by, 8 by + 16). Each block's 36 values are ordered
/// as OpenCV's: cell (0,0), cell (0,1), cell (1,0), cell (1,1) as (x, y), 9 bins each.
class BlockGrid {
 public:
  BlockGrid() = default;
  BlockGrid(int cols, int rows);

  int cols() const { return cols_; }   ///< blocks across
  int rows() const { return rows_; }   ///< blocks down
  bool empty() const { return cols_ <= 0 || rows_ <= 0; }
  /// Cells across / down covered by the grid (blocks + 1).
  int cellCols() const { return cols_ + 1; }
  int cellRows() const { return rows_ + 1; }

  const float* block(int bx, int by) const { return values_.data() + (static_cast<size_t>(by) * cols_ + bx) * kBlockLength; }
  float* block(int bx, int by) { return values_.data() + (static_cast<size_t>(by) * cols_ + bx) * kBlockLength; }
  const std::vector<float>& values() const { return values_; }

  /// Sum of the values of the wb x hb blocks starting at (bx, by), O(1) (call finish() first).
  double sum(int bx, int by, int wb, int hb) const;
  /// Builds the summed-area table used by sum(); compute() calls it.
  void finish();

  /// The descriptor of the window of wb x hb blocks at (bx, by) in OpenCV's
  /// order (blocks column by column: x outer, y inner), as cv::HOGDescriptor::compute gives it.
  std::vector<float> windowDescriptor(int bx, int by, int wb, int hb) const;

 private:
  int cols_ = 0, rows_ = 0;
  std::vector<float> values_;
  std::vector<double> integral_;  // (rows+1) x (cols+1) summed-area table of block sums
};

/// Computes the BlockGrid of an image (CV_8UC1 or CV_8UC3; the image's own pixels
/// only: a sub-matrix does not look at its parent). Pixels where `mask` (CV_8UC1,
/// same size, optional) is 0 cast no votes. An image smaller than one block gives an empty grid.
class HogExtractor {
 public:
  explicit HogExtractor(HogParams params = {});
  const HogParams& params() const { return params_; }
  BlockGrid compute(const cv::Mat& image, const cv::Mat& mask = cv::Mat()) const;

 private:
  HogParams params_;
  // kOpenCv: OpenCV's in-block weight of a pixel for cell c is separable,
  // gauss(i) gauss(j) tent_c(i) tent_c(j); axis_weight_[c][t] = gauss(t) tent_c(t)
  // for the position t in 0..15 along one axis of the block.
  float axis_weight_[kBlockCells][kBlockSize];
};

/// Sum over i of min(a_i, b_i) (SIMD).
float sumOfMinima(const float* a, const float* b, size_t n);

/// Histogram intersection I(H1,H2) = 2 sum_i min(H1_i, H2_i) / (sum H1 + sum H2), in [0, 1];
/// 0 when both are all zero.
float histogramIntersection(const float* h1, const float* h2, size_t n);
float histogramIntersection(const std::vector<float>& h1, const std::vector<float>& h2);

/// The intersection between `window` (the whole grid, e.g. a prototype) and the
/// equally sized window of `scene` at block (bx, by). window_sum = window's sum of values.
float windowIntersection(const BlockGrid& scene, int bx, int by, const BlockGrid& window, double window_sum);

}  // namespace rgbd::hog

// Background HOG statistics (mean, block autocovariance) and the LDA template they whiten.
#include "rgbd/hog_detector/whitened.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace rgbd::whitened {

using hog::kBlockLength;

// ---------------------------------------------------------------- background

BackgroundStats::BackgroundStats(int max_offset) : max_offset_(max_offset) {
  if (max_offset < 0) throw std::invalid_argument("BackgroundStats: max_offset must be >= 0");
  const int n = (2 * max_offset + 1) * (2 * max_offset + 1);
  sums_.assign(n, Eigen::MatrixXd::Zero(kBlockLength, kBlockLength));
  sum_ = Eigen::VectorXd::Zero(kBlockLength);
}

void BackgroundStats::accumulate(const hog::BlockGrid& grid) {
  if (grid.empty()) return;
  const Eigen::Map<const Eigen::MatrixXf> x(grid.values().data(), kBlockLength,
                                            static_cast<Eigen::Index>(grid.cols()) * grid.rows());
  sum_ += x.cast<double>().rowwise().sum();
  blocks_ += static_cast<int64_t>(grid.cols()) * grid.rows();
  grids_.push_back(grid);  // the pairs are summed around the final mean in finish()
}

void BackgroundStats::finish() {
  if (blocks_ == 0) throw std::runtime_error("background statistics: no HOG blocks were accumulated");
  mean_ = sum_ / static_cast<double>(blocks_);
  for (auto& s : sums_) s.setZero();
  // Biased estimator (pair sums over all blocks, not over the pairs): as for the 1-D
  // autocovariance, every window covariance built from it is positive semi-definite
  // (it is the covariance of the windows of the zero-padded, centred grids).
  for (const hog::BlockGrid& grid : grids_) {
    const int C = grid.cols(), R = grid.rows();
    const Eigen::Map<const Eigen::MatrixXf> xf(grid.values().data(), kBlockLength, static_cast<Eigen::Index>(C) * R);
    const Eigen::MatrixXd x = xf.cast<double>().colwise() - mean_;
    // Only offsets with dy > 0, or dy == 0 and dx >= 0: the others are transposes.
    for (int dy = 0; dy <= max_offset_ && dy < R; ++dy)
      for (int dx = -max_offset_; dx <= max_offset_; ++dx) {
        if (dy == 0 && dx < 0) continue;
        const int xa = std::max(0, -dx), xb = std::min(C, C - dx);  // x in [xa, xb)
        const int n = xb - xa;
        if (n <= 0) continue;
        Eigen::MatrixXd& s = sums_[index(dx, dy)];
        for (int y = 0; y + dy < R; ++y)
          s.noalias() += x.middleCols(static_cast<Eigen::Index>(y) * C + xa, n) *
                         x.middleCols(static_cast<Eigen::Index>(y + dy) * C + xa + dx, n).transpose();
      }
  }
  grids_.clear();
  grids_.shrink_to_fit();
  gamma_.assign(sums_.size(), Eigen::MatrixXd());
  for (int dy = 0; dy <= max_offset_; ++dy)
    for (int dx = -max_offset_; dx <= max_offset_; ++dx) {
      if (dy == 0 && dx < 0) continue;
      const int i = index(dx, dy);
      gamma_[i] = sums_[i] / static_cast<double>(blocks_);
      // Gamma(-d) = Gamma(d)^T; for d = 0 that would assign a matrix its own transpose (aliasing).
      if (dx != 0 || dy != 0) gamma_[index(-dx, -dy)] = gamma_[i].transpose();
    }
  // Gamma(0) must be symmetric; the sums make it so up to rounding.
  Eigen::MatrixXd& g0 = gamma_[index(0, 0)];
  g0 = (0.5 * (g0 + g0.transpose())).eval();  // eval: the right side reads g0 transposed
}

Eigen::MatrixXd BackgroundStats::gamma(int dx, int dy) const {
  if (gamma_.empty()) throw std::logic_error("BackgroundStats: finish() first");
  if (std::abs(dx) > max_offset_ || std::abs(dy) > max_offset_)
    throw std::out_of_range("BackgroundStats: offset beyond max_offset");
  return gamma_[index(dx, dy)];
}

Eigen::MatrixXd BackgroundStats::windowCovariance(int wb, int hb) const {
  if (wb - 1 > max_offset_ || hb - 1 > max_offset_)
    throw std::out_of_range("BackgroundStats: window larger than max_offset + 1 blocks");
  const int n = wb * hb;
  Eigen::MatrixXd s(n * kBlockLength, n * kBlockLength);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int dx = j % wb - i % wb, dy = j / wb - i / wb;
      s.block(i * kBlockLength, j * kBlockLength, kBlockLength, kBlockLength) = gamma_[index(dx, dy)];
    }
  return s;
}

Eigen::VectorXd BackgroundStats::windowMean(int wb, int hb) const { return mean_.replicate(wb * hb, 1); }

Eigen::VectorXd ldaTemplate(const Eigen::MatrixXd& sigma, const Eigen::VectorXd& mu_pos, const Eigen::VectorXd& mu_bg,
                            double lambda) {
  Eigen::MatrixXd a = sigma;
  a.diagonal().array() += lambda;
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success)
    throw std::runtime_error("LDA: the background covariance is not positive definite (raise lambda)");
  return llt.solve(mu_pos - mu_bg);
}

}  // namespace rgbd::whitened

#pragma once
// One pixel row's HOG votes as OpenCV's computeGradient makes them (hog.cpp's only user): the
// derivatives of the channel with the largest magnitude, their magnitude and angle, and two
// magnitude shares with their bins. Inline, so that the row loop stays in hog.cpp's passes.
#include <opencv2/core.hpp>
#include <vector>

#include "rgbd/hog_detector/hog.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RGBD_HOG_X86 1
#endif

namespace rgbd::hog::detail {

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

}  // namespace rgbd::hog::detail

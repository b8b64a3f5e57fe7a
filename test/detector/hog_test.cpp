// The HOG of rgbd_hog_detector against cv::HOGDescriptor with the same parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "rgbd/hog_detector/hog.hpp"
#include "test_images.hpp"
#include "test_support.hpp"

namespace {

using namespace rgbd::hog;

// 64x128 window, 16x16 blocks, 8x8 stride and cells, 9 unsigned bins, L2-Hys 0.2, no gamma.
cv::HOGDescriptor openCvHog(double win_sigma) {
  return cv::HOGDescriptor(cv::Size(64, 128), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9, 1, win_sigma,
                           cv::HOGDescriptor::L2Hys, 0.2, false, cv::HOGDescriptor::DEFAULT_NLEVELS, false);
}

// kOpenCv agrees with OpenCV to float rounding: measured max abs differences 1.2e-7 (grey
// 200x160) to 2.1e-7 (TUM 640x480), a few ulps of values up to 1 (hog-detector README).
constexpr double kFloatRounding = 5e-7;

struct Agreement {
  double max_abs = 0;
  double correlation = 0;
  size_t n = 0;
};

Agreement compare(const cv::Mat& image, const HogParams& params, double cv_win_sigma) {
  const BlockGrid grid = HogExtractor(params).compute(image);
  cv::HOGDescriptor hog = openCvHog(cv_win_sigma);
  std::vector<cv::Point> locations;
  for (int y = 0; y + 128 <= image.rows; y += 40)
    for (int x = 0; x + 64 <= image.cols; x += 24) locations.push_back({x - x % 8, y - y % 8});
  std::vector<float> theirs;
  hog.compute(image, theirs, cv::Size(8, 8), cv::Size(0, 0), locations);
  std::vector<float> ours;
  for (const cv::Point& p : locations) {
    const std::vector<float> d = grid.windowDescriptor(p.x / 8, p.y / 8, 7, 15);
    ours.insert(ours.end(), d.begin(), d.end());
  }
  EXPECT_EQ(ours.size(), theirs.size());
  Agreement a;
  a.n = std::min(ours.size(), theirs.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (size_t i = 0; i < a.n; ++i) {
    a.max_abs = std::max(a.max_abs, static_cast<double>(std::abs(ours[i] - theirs[i])));
    sa += ours[i];
    sb += theirs[i];
    saa += double(ours[i]) * ours[i];
    sbb += double(theirs[i]) * theirs[i];
    sab += double(ours[i]) * theirs[i];
  }
  const double n = static_cast<double>(a.n);
  a.correlation = (sab - sa * sb / n) / std::sqrt((saa - sa * sa / n) * (sbb - sb * sb / n));
  return a;
}

TEST(Hog, OpenCvWeightingMatchesCvHogDescriptorOnSyntheticImage) {
  const cv::Mat image = rgbd::detector_test::texturedImage({320, 240}, 7);
  const Agreement a = compare(image, HogParams{}, -1);  // cv default winSigma = 4
  std::cout << "kOpenCv vs cv::HOGDescriptor (synthetic 320x240, " << a.n << " values): max abs diff "
            << a.max_abs << ", correlation " << a.correlation << "\n";
  EXPECT_LT(a.max_abs, kFloatRounding);
  EXPECT_GT(a.correlation, 0.999999);
}

TEST(Hog, OpenCvWeightingMatchesCvHogDescriptorWhenWidthIsNotAMultipleOfFour) {
  // OpenCV breaks channel ties differently in its SIMD body and its scalar tail.
  const Agreement a = compare(rgbd::detector_test::texturedImage({326, 250}, 8), HogParams{}, -1);
  std::cout << "kOpenCv vs cv::HOGDescriptor (synthetic 326x250): max abs diff " << a.max_abs << "\n";
  EXPECT_LT(a.max_abs, kFloatRounding);
}

TEST(Hog, OpenCvWeightingMatchesCvHogDescriptorOnGreyImage) {
  cv::Mat grey;
  cv::cvtColor(rgbd::detector_test::texturedImage({200, 160}, 3), grey, cv::COLOR_RGB2GRAY);
  const Agreement a = compare(grey, HogParams{}, -1);
  std::cout << "kOpenCv vs cv::HOGDescriptor (grey 200x160): max abs diff " << a.max_abs << "\n";
  EXPECT_LT(a.max_abs, kFloatRounding);
}

TEST(Hog, OpenCvWeightingMatchesCvHogDescriptorOnRealFrame) {
  RGBD_REQUIRE_SHARED_DATA(path, "tum/TUM_color.png");
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  const Agreement a = compare(image, HogParams{}, -1);
  std::cout << "kOpenCv vs cv::HOGDescriptor (TUM 640x480, " << a.n << " values): max abs diff " << a.max_abs
            << ", correlation " << a.correlation << "\n";
  EXPECT_LT(a.max_abs, kFloatRounding);
}

TEST(Hog, CellSharedWeightingAgreesCloselyWithUnweightedCvHog) {
  // cv cannot turn its in-block bilinear split off; with a huge winSigma (no Gaussian)
  // it differs from the shared cells only by the vote tails cut at block borders.
  const cv::Mat image = rgbd::detector_test::texturedImage({320, 240}, 7);
  HogParams params;
  params.weighting = Weighting::kCellShared;
  const Agreement a = compare(image, params, 1e6);
  std::cout << "kCellShared vs cv::HOGDescriptor(winSigma=1e6) (synthetic 320x240): max abs diff " << a.max_abs
            << ", correlation " << a.correlation << "\n";
  EXPECT_GT(a.correlation, 0.95);
}

TEST(Hog, BlocksAreL2HysNormalised) {
  const BlockGrid grid = HogExtractor().compute(rgbd::detector_test::texturedImage({96, 96}, 1));
  ASSERT_EQ(grid.cols(), 11);
  ASSERT_EQ(grid.rows(), 11);
  for (int by = 0; by < grid.rows(); ++by)
    for (int bx = 0; bx < grid.cols(); ++bx) {
      const float* b = grid.block(bx, by);
      double n2 = 0;
      for (int i = 0; i < kBlockLength; ++i) {
        EXPECT_GE(b[i], 0.0f);
        n2 += double(b[i]) * b[i];
      }
      EXPECT_NEAR(std::sqrt(n2), 1.0, 5e-3);  // 1 / (norm + 1e-3) after clipping
    }
}

TEST(Hog, TooSmallImageGivesEmptyGridAndBadTypeThrows) {
  EXPECT_TRUE(HogExtractor().compute(cv::Mat(15, 40, CV_8UC3, cv::Scalar::all(3))).empty());
  EXPECT_EQ(HogExtractor().compute(cv::Mat(16, 16, CV_8UC3, cv::Scalar::all(3))).cols(), 1);
  EXPECT_THROW(HogExtractor().compute(cv::Mat(32, 32, CV_32F)), std::invalid_argument);
}

TEST(Hog, MaskedPixelsCastNoVotes) {
  const cv::Mat image = rgbd::detector_test::texturedImage({64, 64}, 5);
  const BlockGrid all_masked = HogExtractor().compute(image, cv::Mat(64, 64, CV_8UC1, cv::Scalar(0)));
  for (float v : all_masked.values()) EXPECT_EQ(v, 0.0f);
}

TEST(Intersection, KnownHistograms) {
  const std::vector<float> a{1, 2, 3, 0}, b{3, 2, 1, 0}, zero(4, 0.0f), c{0, 0, 0, 5};
  // 2 * (1 + 2 + 1) / (6 + 6)
  EXPECT_NEAR(histogramIntersection(a, b), 8.0 / 12.0, 1e-6);
  EXPECT_NEAR(histogramIntersection(a, a), 1.0, 1e-6);
  EXPECT_NEAR(histogramIntersection(a, c), 0.0, 1e-6);
  EXPECT_EQ(histogramIntersection(zero, zero), 0.0f);
  // 2 * 1 / (1 + 3): a histogram against a multiple of itself is not 1.
  EXPECT_NEAR(histogramIntersection(std::vector<float>{1}, std::vector<float>{3}), 0.5, 1e-6);
  EXPECT_THROW(histogramIntersection(a, std::vector<float>{1}), std::invalid_argument);
  // Long vectors exercise the SIMD path and its tail.
  std::vector<float> x(1001), y(1001);
  double mins = 0, sx = 0, sy = 0;
  for (int i = 0; i < 1001; ++i) {
    x[i] = static_cast<float>((i * 37) % 11);
    y[i] = static_cast<float>((i * 17) % 7);
    mins += std::min(x[i], y[i]);
    sx += x[i];
    sy += y[i];
  }
  EXPECT_NEAR(histogramIntersection(x, y), 2 * mins / (sx + sy), 1e-5);
}

TEST(Intersection, WindowIntersectionEqualsDescriptorIntersection) {
  const BlockGrid scene = HogExtractor().compute(rgbd::detector_test::texturedImage({160, 120}, 9));
  const BlockGrid proto = HogExtractor().compute(rgbd::detector_test::texturedImage({48, 64}, 10));
  const std::vector<float> p = proto.windowDescriptor(0, 0, proto.cols(), proto.rows());
  double psum = 0;
  for (float v : p) psum += v;
  const std::vector<float> w = scene.windowDescriptor(3, 2, proto.cols(), proto.rows());
  EXPECT_NEAR(windowIntersection(scene, 3, 2, proto, psum), histogramIntersection(w, p), 1e-5);
}

}  // namespace

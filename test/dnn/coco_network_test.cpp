// CocoNetwork against the graph's own answer: YOLOX-Nano's final output (anchors x 85, batch 1)
// is what the per-level head maps gathered by run() must equal, image by image in a batch.
#include <gtest/gtest.h>

#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/dnn_detector/coco_network.hpp"
#include "test_support.hpp"

namespace {

using rgbd::dnn::CocoNetwork;

constexpr const char* kYolox = "yolox-nano/yolox_nano.onnx";

// The graph's own output for one image letterboxed as the README says (top-left, 114, BGR).
cv::Mat graphRows(const std::string& model, const cv::Mat& rgb, cv::Size input) {
  cv::dnn::Net net = cv::dnn::readNet(model);
  const double r = std::min(double(input.width) / rgb.cols, double(input.height) / rgb.rows);
  cv::Mat canvas(input, CV_8UC3, cv::Scalar::all(114)), resized, bgr;
  cv::resize(rgb, resized, cv::Size(int(rgb.cols * r), int(rgb.rows * r)), 0, 0, cv::INTER_LINEAR);
  cv::cvtColor(resized, bgr, cv::COLOR_RGB2BGR);
  bgr.copyTo(canvas(cv::Rect(0, 0, resized.cols, resized.rows)));
  net.setInput(cv::dnn::blobFromImage(canvas, 1.0, input, cv::Scalar(), false, false));
  const cv::Mat out = net.forward();
  return cv::Mat(out.size[1], out.size[2], CV_32F, const_cast<float*>(out.ptr<float>())).clone();
}

TEST(CocoNetwork, BatchRowsEqualTheGraphsOwnOutputPerImage) {
  RGBD_REQUIRE_SHARED_MODEL(model, kYolox);
  RGBD_REQUIRE_SHARED_DATA(tum, "tum/TUM_color.png");
  cv::Mat bgr = cv::imread(tum), rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const cv::Mat a = rgb(cv::Rect(100, 80, 200, 160)).clone(), b = rgb(cv::Rect(300, 200, 120, 240)).clone();
  CocoNetwork net({model, 1});
  const cv::Size input(128, 96);
  const auto out = net.run({a, b}, input);
  ASSERT_EQ(out.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const cv::Mat expected = graphRows(model, i == 0 ? a : b, input);
    ASSERT_EQ(out[i].rows.rows, expected.rows);  // (16*12 + 8*6 + 4*3) anchors
    EXPECT_EQ(expected.rows, 16 * 12 + 8 * 6 + 4 * 3);
    EXPECT_LT(cv::norm(out[i].rows, expected, cv::NORM_INF), 1e-4) << "image " << i;
  }
  // The two images differ, so a batch that mixed them up would not match both.
  EXPECT_GT(cv::norm(out[0].rows, out[1].rows, cv::NORM_INF), 0.1);
}

TEST(CocoNetwork, DecodesTheAnchorsAsTheModelsReadmeSays) {
  RGBD_REQUIRE_SHARED_MODEL(model, kYolox);
  RGBD_REQUIRE_SHARED_DATA(tum, "tum/TUM_color.png");
  cv::Mat bgr = cv::imread(tum), rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  CocoNetwork net({model, 1});
  const auto out = net.run({rgb}, cv::Size(320, 256));
  const auto& o = out[0];
  EXPECT_DOUBLE_EQ(o.scale, 0.5);  // 640x480 into 320x256: min(0.5, 0.533)
  ASSERT_EQ(o.anchors.size(), size_t(40 * 32 + 20 * 16 + 10 * 8));
  // Anchor 41 is stride 8, cell (1, 1): cx = (tx + 1) * 8.
  const float* row = o.rows.ptr<float>(41);
  EXPECT_FLOAT_EQ(o.anchors[41].box.x + o.anchors[41].box.width / 2, (row[0] + 1) * 8);
  EXPECT_FLOAT_EQ(o.anchors[41].box.width, std::exp(row[2]) * 8);
  // The first stride-32 anchor: cell (0, 0) of the third level.
  const size_t first32 = 40 * 32 + 20 * 16;
  const float* r32 = o.rows.ptr<float>(int(first32));
  EXPECT_FLOAT_EQ(o.anchors[first32].box.y + o.anchors[first32].box.height / 2, r32[1] * 32);
  EXPECT_FLOAT_EQ(o.anchors[first32].score(rgbd::dnn::kCocoBackpack), r32[4] * r32[5 + 24]);
  // The feature maps: 64 channels at 40x32, 20x16, 10x8.
  EXPECT_EQ(o.cls_features[0].size[0], 64);
  EXPECT_EQ(o.cls_features[0].size[1], 32);
  EXPECT_EQ(o.cls_features[0].size[2], 40);
  EXPECT_EQ(o.cls_features[2].size[2], 10);
  // TUM's office holds chairs (COCO 56): some anchor says so.
  float chair = 0;
  for (const auto& a : o.anchors) chair = std::max(chair, a.score(56));
  EXPECT_GT(chair, 0.3f);
}

TEST(CocoNetwork, RefusesAMissingOrWrongModelWithOneLine) {
  try {
    CocoNetwork net({"/nonexistent/yolox.onnx", 1});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "model '/nonexistent/yolox.onnx': no such file");
  }
  rgbd::test::TempDir dir;
  const std::string junk = dir.str() + "/junk.onnx";
  { std::FILE* f = std::fopen(junk.c_str(), "w"); std::fputs("not a network", f); std::fclose(f); }
  try {
    CocoNetwork net({junk, 1});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("model '" + junk + "': does not load", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(CocoNetwork, RefusesAnInputThatIsNotAMultipleOf32) {
  RGBD_REQUIRE_SHARED_MODEL(model, kYolox);
  CocoNetwork net({model, 1});
  const cv::Mat img(64, 64, CV_8UC3, cv::Scalar::all(100));
  EXPECT_THROW(net.run({img}, cv::Size(100, 64)), std::invalid_argument);
  EXPECT_THROW(net.run({}, cv::Size(64, 64)), std::invalid_argument);
  EXPECT_THROW(net.run({cv::Mat(64, 64, CV_8UC1)}, cv::Size(64, 64)), std::invalid_argument);
}

}  // namespace

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "rgbd/compression.hpp"
#include "rgbd/frame_codec.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/label_codec.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/segmentation.hpp"
#include "test_support.hpp"

using namespace rgbd;

namespace {

RgbdFrame gradientFrame(int w = 640, int h = 480) {
  RgbdFrame f;
  f.color = cv::Mat(h, w, CV_8UC3);
  f.depth = cv::Mat(h, w, CV_16UC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      f.color.at<cv::Vec3b>(v, u) = {static_cast<uchar>(u % 256), static_cast<uchar>(v % 256), static_cast<uchar>((u + v) % 256)};
      f.depth.at<uint16_t>(v, u) = static_cast<uint16_t>(u < 10 ? 0 : 800 + u + v);
    }
  f.camera.width = w;
  f.camera.height = h;
  f.utime = 1234567;
  f.seq = 42;
  f.source = "test:gradient";
  return f;
}

}  // namespace

TEST(CameraModel, BackProjectThenProjectIsIdentity) {
  CameraModel c;  // Kinect defaults
  const Eigen::Vector3f p = c.backProject(100.0, 400.0, 2.0);
  EXPECT_NEAR(p.x(), (100.0 - 319.5) * 2.0 / 525.0, 1e-6);
  EXPECT_NEAR(p.y(), (400.0 - 239.5) * 2.0 / 525.0, 1e-6);
  double u, v;
  ASSERT_TRUE(c.project(p, u, v));
  EXPECT_NEAR(u, 100.0, 1e-4);
  EXPECT_NEAR(v, 400.0, 1e-4);
  EXPECT_FALSE(c.project(Eigen::Vector3f(0, 0, -1), u, v));
}

TEST(CameraModel, SubsampledGridMapsSamplePixels) {
  CameraModel c;
  const CameraModel half = c.subsampled(2);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  // Full-grid pixel (200, 100) is grid pixel (100, 50): both see the same ray.
  const Eigen::Vector3f a = c.backProject(200, 100, 1.5), b = half.backProject(100, 50, 1.5);
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-6);
}

TEST(CameraModel, ProblemNamesBadIntrinsics) {
  CameraModel c;
  EXPECT_EQ(c.problem(), "");
  c.fx = 0;
  EXPECT_NE(c.problem().find("focal"), std::string::npos);
}

TEST(Compression, ZlibRoundTripAndErrors) {
  std::vector<uint8_t> data(10000);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i / 37);
  const auto packed = zlibCompress(data.data(), data.size(), 6);
  EXPECT_LT(packed.size(), data.size() / 10);
  EXPECT_EQ(zlibDecompress(packed.data(), packed.size(), data.size()), data);
  EXPECT_THROW(zlibDecompress(packed.data(), packed.size(), data.size() - 1), CodecError);
  EXPECT_THROW(zlibDecompress(packed.data(), packed.size(), data.size() + 1), CodecError);
  std::vector<uint8_t> corrupt = packed;
  corrupt[corrupt.size() / 2] ^= 0xFF;
  corrupt[2] ^= 0x55;
  EXPECT_THROW(zlibDecompress(corrupt.data(), corrupt.size(), data.size()), CodecError);
  EXPECT_THROW(zlibDecompress(packed.data(), packed.size() / 2, data.size()), CodecError);
}

TEST(Compression, ZstdRoundTripAndErrors) {
  std::vector<uint8_t> data(10000);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i / 37);
  const auto packed = zstdCompress(data.data(), data.size(), 1);
  EXPECT_LT(packed.size(), data.size() / 10);
  std::vector<uint8_t> out(data.size());
  zstdDecompressInto(packed.data(), packed.size(), out.data(), out.size());
  EXPECT_EQ(out, data);
  EXPECT_THROW(zstdDecompressInto(packed.data(), packed.size(), out.data(), data.size() - 1), CodecError);
  std::vector<uint8_t> longer(data.size() + 1);
  EXPECT_THROW(zstdDecompressInto(packed.data(), packed.size(), longer.data(), longer.size()), CodecError);
  std::vector<uint8_t> corrupt = packed;
  corrupt[0] ^= 0xFF;  // the magic number
  EXPECT_THROW(zstdDecompressInto(corrupt.data(), corrupt.size(), out.data(), out.size()), CodecError);
  corrupt = packed;
  corrupt[corrupt.size() / 2] ^= 0xFF;
  corrupt[corrupt.size() / 2 + 1] ^= 0x55;
  try {  // a flipped payload byte either fails to decode or decodes to other bytes; never silently equal
    zstdDecompressInto(corrupt.data(), corrupt.size(), out.data(), out.size());
    EXPECT_NE(out, data);
  } catch (const CodecError&) {
  }
  EXPECT_THROW(zstdDecompressInto(packed.data(), packed.size() / 2, out.data(), out.size()), CodecError);
  EXPECT_THROW(zstdCompress(data.data(), data.size(), 0), CodecError);
}

// RFC 4648's test vectors, and the rejection of what is not base64.
TEST(Compression, Base64KnownVectorsAndRoundTrip) {
  auto bytes = [](const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); };
  EXPECT_EQ(base64Encode(bytes("")), "");
  EXPECT_EQ(base64Encode(bytes("f")), "Zg==");
  EXPECT_EQ(base64Encode(bytes("fo")), "Zm8=");
  EXPECT_EQ(base64Encode(bytes("foo")), "Zm9v");
  EXPECT_EQ(base64Encode(bytes("foobar")), "Zm9vYmFy");
  EXPECT_EQ(base64Decode("Zm9vYg=="), bytes("foob"));
  EXPECT_EQ(base64Decode("Zm9vYmE="), bytes("fooba"));
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<uint8_t>(i);
  EXPECT_EQ(base64Decode(base64Encode(all)), all);
  EXPECT_THROW(base64Decode("Zm9"), CodecError);       // not a multiple of 4
  EXPECT_THROW(base64Decode("Zm9*"), CodecError);      // outside the alphabet
  EXPECT_THROW(base64Decode("Zg==Zm9v"), CodecError);  // padding before the end
  EXPECT_THROW(base64Decode("Z==="), CodecError);      // three pads
}

TEST(FrameCodec, RawRoundTripIsExact) {
  const RgbdFrame f = gradientFrame();
  const frame_t msg = encodeFrame(f, {ColorEncoding::kRaw, 90, DepthEncoding::kRaw, 1});
  EXPECT_EQ(msg.color_size, 640 * 480 * 3);
  EXPECT_EQ(msg.depth_size, 640 * 480 * 2);
  const RgbdFrame g = decodeFrame(msg);
  EXPECT_EQ(cv::norm(f.color, g.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(f.depth, g.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(g.seq, 42);
  EXPECT_EQ(g.utime, 1234567);
  EXPECT_EQ(g.source, "test:gradient");
  EXPECT_EQ(g.camera.width, 640);
}

TEST(FrameCodec, CompressedDepthIsExactAndJpegIsClose) {
  const RgbdFrame f = gradientFrame();
  const frame_t zstd = encodeFrame(f, {});  // the default: JPEG 90 + zstd 1
  EXPECT_EQ(zstd.depth_encoding, +frame_t::DEPTH_U16_MM_ZSTD);
  EXPECT_LT(zstd.depth_size, 640 * 480 * 2);
  EXPECT_EQ(cv::norm(f.depth, decodeFrame(zstd).depth, cv::NORM_INF), 0.0);  // zstd is lossless
  const frame_t msg = encodeFrame(f, {ColorEncoding::kJpeg, 95, DepthEncoding::kZlib, 1});
  EXPECT_EQ(msg.color_encoding, +frame_t::COLOR_JPEG);
  EXPECT_EQ(msg.depth_encoding, +frame_t::DEPTH_U16_MM_ZLIB);
  EXPECT_LT(msg.depth_size, 640 * 480 * 2);
  const RgbdFrame g = decodeFrame(msg);
  EXPECT_EQ(cv::norm(f.depth, g.depth, cv::NORM_INF), 0.0);  // zlib is lossless
  // JPEG at quality 95: mean absolute error of a few grey levels, and the channel order kept.
  cv::Mat diff;
  cv::absdiff(f.color, g.color, diff);
  const cv::Scalar mean = cv::mean(diff);
  for (int c = 0; c < 3; ++c) EXPECT_LT(mean[c], 4.0) << "channel " << c;
}

TEST(FrameCodec, DecodeColourLeavesTheDepthOut) {
  const RgbdFrame f = gradientFrame();
  const frame_t msg = encodeFrame(f, {});
  const RgbdFrame all = decodeFrame(msg), colour = decodeColour(msg);
  EXPECT_TRUE(colour.depth.empty());
  ASSERT_EQ(colour.color.size(), all.color.size());
  EXPECT_EQ(cv::norm(colour.color, all.color, cv::NORM_INF), 0.0);
  EXPECT_EQ(colour.seq, all.seq);
  EXPECT_EQ(colour.utime, all.utime);
  EXPECT_EQ(colour.camera.fx, all.camera.fx);
}

TEST(FrameCodec, RejectsMismatchedImages) {
  RgbdFrame f = gradientFrame();
  f.depth = cv::Mat::zeros(240, 320, CV_16UC1);
  try {
    encodeFrame(f, {});
    FAIL() << "a 320x240 depth with a 640x480 colour was encoded";
  } catch (const CodecError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
  f = gradientFrame();
  f.color.convertTo(f.color, CV_16UC3);
  EXPECT_THROW(encodeFrame(f, {}), CodecError);
}

TEST(FrameCodec, CorruptJpegThrowsCodecError) {
  frame_t msg = encodeFrame(gradientFrame(64, 48), {ColorEncoding::kJpeg, 90, DepthEncoding::kRaw, 1});
  msg.color_data.resize(40);
  msg.color_size = 40;
  EXPECT_THROW(decodeFrame(msg), CodecError);
}

TEST(FrameCodec, DepthScaleToMillimetres) {
  cv::Mat tum(1, 3, CV_16UC1);
  tum.at<uint16_t>(0, 0) = 0;
  tum.at<uint16_t>(0, 1) = 5000;   // 1 m at TUM's 5000 units per metre
  tum.at<uint16_t>(0, 2) = 12345;  // 2.469 m
  const cv::Mat mm = depthToMillimetres(tum, 5000.0);
  EXPECT_EQ(mm.at<uint16_t>(0, 0), 0);
  EXPECT_EQ(mm.at<uint16_t>(0, 1), 1000);
  EXPECT_EQ(mm.at<uint16_t>(0, 2), 2469);
}

TEST(LabelCodec, RoundTripAndUnknownLabel) {
  Segmentation s;
  s.frame_width = 64;
  s.frame_height = 48;
  s.label_step = 2;
  s.labels = cv::Mat::zeros(24, 32, CV_16UC1);
  s.labels(cv::Rect(4, 4, 8, 8)).setTo(7);
  Segment seg;
  seg.id = 7;
  seg.num_points = 64;
  seg.bbox = {8, 8, 16, 16};
  seg.radius = 0.1f;
  s.segments.push_back(seg);
  const segment_list_t msg = toMessage(s);
  EXPECT_EQ(msg.label_encoding, +segment_list_t::LABELS_U16_ZLIB);
  const Segmentation back = fromMessage(msg);
  EXPECT_EQ(cv::norm(back.labels, s.labels, cv::NORM_INF), 0.0);
  ASSERT_EQ(back.segments.size(), 1u);
  EXPECT_EQ(back.segments[0].bbox, seg.bbox);
  s.labels.at<uint16_t>(0, 0) = 9;  // no segment has id 9
  EXPECT_THROW(fromMessage(toMessage(s, -1)), CodecError);
}

TEST(FrameCodec, RealTumFrameSurvivesEncoding) {
  RGBD_REQUIRE_SHARED_DATA(color_path, "tum/TUM_color.png");
  RGBD_REQUIRE_SHARED_DATA(depth_path, "tum/TUM_depth.png");
  RgbdFrame f;
  cv::cvtColor(cv::imread(color_path, cv::IMREAD_COLOR), f.color, cv::COLOR_BGR2RGB);
  f.depth = depthToMillimetres(cv::imread(depth_path, cv::IMREAD_UNCHANGED), 5000.0);
  const frame_t msg = encodeFrame(f, {ColorEncoding::kJpeg, 90, DepthEncoding::kZlib, 1});
  const RgbdFrame g = decodeFrame(msg);
  EXPECT_EQ(cv::norm(f.depth, g.depth, cv::NORM_INF), 0.0);
  EXPECT_LT(msg.depth_size, f.depth.total() * 2);
}

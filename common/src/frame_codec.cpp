#include "rgbd/frame_codec.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rgbd/compression.hpp"
#include "rgbd/frame_t.hpp"

namespace rgbd {
namespace {

std::string sizeText(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

}  // namespace

frame_t encodeFrame(const RgbdFrame& frame, const FrameEncoding& encoding) {
  if (frame.color.empty() || frame.color.type() != CV_8UC3)
    throw CodecError("colour image must be non-empty 8-bit 3-channel RGB");
  if (frame.depth.empty() || frame.depth.type() != CV_16UC1)
    throw CodecError("depth image must be non-empty 16-bit single-channel millimetres");
  if (frame.color.size() != frame.depth.size())
    throw CodecError("depth image is " + sizeText(frame.depth) + " but colour image is " + sizeText(frame.color));

  frame_t msg;
  msg.utime = frame.utime;
  msg.seq = frame.seq;
  msg.width = frame.color.cols;
  msg.height = frame.color.rows;
  msg.camera = frame.camera.toMessage();
  msg.source = frame.source;

  const cv::Mat color = frame.color.isContinuous() ? frame.color : frame.color.clone();
  if (encoding.color == ColorEncoding::kJpeg) {
    if (encoding.jpeg_quality < 1 || encoding.jpeg_quality > 100)
      throw CodecError("JPEG quality must be 1..100, got " + std::to_string(encoding.jpeg_quality));
    cv::Mat bgr;
    cv::cvtColor(color, bgr, cv::COLOR_RGB2BGR);  // imencode expects BGR
    cv::imencode(".jpg", bgr, msg.color_data, {cv::IMWRITE_JPEG_QUALITY, encoding.jpeg_quality});
    msg.color_encoding = frame_t::COLOR_JPEG;
  } else {
    msg.color_data.assign(color.data, color.data + color.total() * color.elemSize());
    msg.color_encoding = frame_t::COLOR_RGB8;
  }
  msg.color_size = static_cast<int32_t>(msg.color_data.size());

  // uint16 in memory is little-endian on every machine we target (x86-64, arm64).
  const cv::Mat depth = frame.depth.isContinuous() ? frame.depth : frame.depth.clone();
  const size_t depth_bytes = depth.total() * depth.elemSize();
  if (encoding.depth == DepthEncoding::kZlib) {
    msg.depth_data = zlibCompress(depth.data, depth_bytes, encoding.zlib_level);
    msg.depth_encoding = frame_t::DEPTH_U16_MM_ZLIB;
  } else if (encoding.depth == DepthEncoding::kZstd) {
    msg.depth_data = zstdCompress(depth.data, depth_bytes, encoding.zstd_level);
    msg.depth_encoding = frame_t::DEPTH_U16_MM_ZSTD;
  } else {
    msg.depth_data.assign(depth.data, depth.data + depth_bytes);
    msg.depth_encoding = frame_t::DEPTH_U16_MM;
  }
  msg.depth_size = static_cast<int32_t>(msg.depth_data.size());
  return msg;
}

RgbdFrame decodeColour(const frame_t& msg) {
  RgbdFrame frame;
  frame.utime = msg.utime;
  frame.seq = msg.seq;
  frame.source = msg.source;
  frame.camera = CameraModel::fromMessage(msg.camera, msg.width, msg.height);
  const size_t pixels = static_cast<size_t>(msg.width) * static_cast<size_t>(msg.height);

  if (msg.color_encoding == frame_t::COLOR_JPEG) {
    cv::Mat bgr;
    try {
      bgr = cv::imdecode(msg.color_data, cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
      throw CodecError(std::string("colour JPEG does not decode: ") + e.what());
    }
    if (bgr.empty()) throw CodecError("colour JPEG does not decode");
    if (bgr.cols != msg.width || bgr.rows != msg.height)
      throw CodecError("colour JPEG is " + sizeText(bgr) + " but the frame says " + std::to_string(msg.width) + "x" +
                       std::to_string(msg.height));
    cv::cvtColor(bgr, bgr, cv::COLOR_BGR2RGB);  // in place: no second 0.9 MB image
    frame.color = bgr;
  } else if (msg.color_encoding == frame_t::COLOR_RGB8) {
    if (msg.color_data.size() != pixels * 3)
      throw CodecError("raw colour has " + std::to_string(msg.color_data.size()) + " bytes, expected " +
                       std::to_string(pixels * 3));
    frame.color = cv::Mat(msg.height, msg.width, CV_8UC3);
    std::copy(msg.color_data.begin(), msg.color_data.end(), frame.color.data);
  } else {
    throw CodecError("unknown colour encoding " + std::to_string(msg.color_encoding));
  }
  return frame;
}

RgbdFrame decodeFrame(const frame_t& msg) {
  RgbdFrame frame = decodeColour(msg);
  const size_t pixels = static_cast<size_t>(msg.width) * static_cast<size_t>(msg.height);
  frame.depth = cv::Mat(msg.height, msg.width, CV_16UC1);
  const size_t depth_bytes = pixels * 2;
  if (msg.depth_encoding == frame_t::DEPTH_U16_MM_ZLIB) {
    zlibDecompressInto(msg.depth_data.data(), msg.depth_data.size(), frame.depth.data, depth_bytes);
  } else if (msg.depth_encoding == frame_t::DEPTH_U16_MM_ZSTD) {
    zstdDecompressInto(msg.depth_data.data(), msg.depth_data.size(), frame.depth.data, depth_bytes);
  } else if (msg.depth_encoding == frame_t::DEPTH_U16_MM) {
    if (msg.depth_data.size() != depth_bytes)
      throw CodecError("raw depth has " + std::to_string(msg.depth_data.size()) + " bytes, expected " +
                       std::to_string(depth_bytes));
    std::copy(msg.depth_data.begin(), msg.depth_data.end(), frame.depth.data);
  } else {
    throw CodecError("unknown depth encoding " + std::to_string(msg.depth_encoding));
  }
  return frame;
}

cv::Mat depthToMillimetres(const cv::Mat& depth16, double units_per_metre) {
  if (depth16.type() != CV_16UC1) throw CodecError("depth image must be 16-bit single-channel");
  if (!(units_per_metre > 0.0)) throw CodecError("depth scale must be positive");
  cv::Mat mm;
  depth16.convertTo(mm, CV_16UC1, 1000.0 / units_per_metre);  // saturates; 0 stays 0
  return mm;
}

}  // namespace rgbd

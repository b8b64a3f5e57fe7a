#include "rgbd/label_codec.hpp"

#include <string>
#include <vector>

#include "rgbd/compression.hpp"
#include "rgbd/segment_list_t.hpp"

namespace rgbd {

void encodeLabels(const cv::Mat& labels, int step, int zlib_level, segment_list_t& msg) {
  if (labels.type() != CV_16UC1) throw CodecError("label image must be 16-bit single-channel");
  const cv::Mat continuous = labels.isContinuous() ? labels : labels.clone();
  const size_t bytes = continuous.total() * 2;
  msg.label_width = continuous.cols;
  msg.label_height = continuous.rows;
  msg.label_step = step;
  if (zlib_level >= 0) {
    msg.label_data = zlibCompress(continuous.data, bytes, zlib_level);
    msg.label_encoding = segment_list_t::LABELS_U16_ZLIB;
  } else {
    msg.label_data.assign(continuous.data, continuous.data + bytes);
    msg.label_encoding = segment_list_t::LABELS_U16;
  }
  msg.label_size = static_cast<int32_t>(msg.label_data.size());
}

cv::Mat decodeLabels(const segment_list_t& msg) {
  cv::Mat labels(msg.label_height, msg.label_width, CV_16UC1);
  const size_t bytes = labels.total() * 2;
  if (msg.label_encoding == segment_list_t::LABELS_U16_ZLIB) {
    const std::vector<uint8_t> raw = zlibDecompress(msg.label_data.data(), msg.label_data.size(), bytes);
    std::copy(raw.begin(), raw.end(), labels.data);
  } else if (msg.label_encoding == segment_list_t::LABELS_U16 && msg.label_data.size() == bytes) {
    std::copy(msg.label_data.begin(), msg.label_data.end(), labels.data);
  } else {
    throw CodecError("label image has an unknown encoding or the wrong size");
  }
  // Every label is a segment's id: a table of the 2^16 labels keeps this pass over the
  // pixels flat (a std::set per pixel was 5% of hog-detector's CPU).
  std::vector<uint8_t> known(1 << 16, 0);
  known[0] = 1;
  for (const auto& s : msg.segments) known[static_cast<uint16_t>(s.id)] = 1;
  const uint16_t* px = labels.ptr<uint16_t>();  // freshly allocated: continuous
  for (size_t i = 0, n = labels.total(); i < n; ++i)
    if (!known[px[i]]) throw CodecError("label image holds " + std::to_string(px[i]) + ", which is no segment's id");
  return labels;
}

}  // namespace rgbd

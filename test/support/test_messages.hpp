#pragma once
// Small valid messages of every type, for tests and the test publisher.
#include <cmath>
#include <random>

#include "rgbd/frame_codec.hpp"
#include "rgbd/message_validation.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/network_evidence.hpp"
#include "rgbd/segment_evidence_list_t.hpp"
#include "rgbd/segmentation.hpp"

namespace rgbd::test {

/// A width x height frame of a colour ramp and a depth slope (near 1 m).
inline RgbdFrame makeRgbdFrame(int width, int height, int64_t seq = 1) {
  RgbdFrame f;
  f.color = cv::Mat(height, width, CV_8UC3);
  f.depth = cv::Mat(height, width, CV_16UC1);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      f.color.at<cv::Vec3b>(v, u) = {static_cast<uchar>(u), static_cast<uchar>(v), static_cast<uchar>(u ^ v)};
      f.depth.at<uint16_t>(v, u) = static_cast<uint16_t>(1000 + u + 2 * v);
    }
  f.camera.width = width;
  f.camera.height = height;
  f.camera.cx = (width - 1) / 2.0;
  f.camera.cy = (height - 1) / 2.0;
  f.seq = seq;
  f.utime = 1700000000000000 + seq * 33333;
  f.source = "test";
  return f;
}

inline frame_t makeFrame(int width, int height, bool compressed, int64_t seq = 1) {
  FrameEncoding enc;
  enc.color = compressed ? ColorEncoding::kJpeg : ColorEncoding::kRaw;
  enc.depth = compressed ? DepthEncoding::kZlib : DepthEncoding::kRaw;
  return encodeFrame(makeRgbdFrame(width, height, seq), enc);
}

/// An organized 8x6 cloud of a frame 16x12 at grid step 2, normals toward the camera.
inline point_cloud_t makeCloud() {
  point_cloud_t m;
  m.utime = 1700000000000000;
  m.seq = 1;
  m.frame_width = 16;
  m.frame_height = 12;
  m.camera = CameraModel().toMessage();
  m.width = 8;
  m.height = 6;
  m.grid_step = 2;
  m.filter_mode = point_cloud_t::MODE_FAST;
  m.encoding = point_cloud_t::ENCODING_FLOAT;
  m.num_points = m.num_xy = m.num_normals = 48;
  m.num_packed_normals = 0;
  for (int i = 0; i < 48; ++i) {
    m.x.push_back(0.01f * (i % 8));
    m.y.push_back(0.01f * (i / 8));
    m.z.push_back(i == 5 ? std::nanf("") : 1.0f);
    m.rgb.push_back(0x00102030);
    m.normal_x.push_back(0.0f);
    m.normal_y.push_back(0.0f);
    m.normal_z.push_back(-1.0f);
  }
  return m;
}

/// makeCloud() in ENCODING_GRID: z + colour + int16 normals (x, y follow from z).
inline point_cloud_t makeGridCloud() {
  point_cloud_t m = makeCloud();
  m.encoding = point_cloud_t::ENCODING_GRID;
  m.num_xy = m.num_normals = 0;
  m.x.clear();
  m.y.clear();
  m.normal_x.clear();
  m.normal_y.clear();
  m.normal_z.clear();
  m.num_packed_normals = m.num_points;
  m.packed_normal_x.assign(48, 0);
  m.packed_normal_y.assign(48, 0);
  m.packed_normal_z.assign(48, -32767);
  return m;
}

inline segment_list_t makeSegments() {
  Segmentation s;
  s.utime = 1700000000000000;
  s.seq = 1;
  s.frame_width = 64;
  s.frame_height = 48;
  s.label_step = 1;
  s.labels = cv::Mat::zeros(48, 64, CV_16UC1);
  for (int id = 1; id <= 2; ++id) {
    Segment seg;
    seg.id = id;
    seg.num_points = 100;
    seg.centroid = {0.1f * id, 0.0f, 1.5f};
    seg.radius = 0.2f;
    seg.extent = {0.3f, 0.2f, 0.1f};
    seg.bbox = {10 * id, 10, 10, 10};
    seg.mean_lab = {50, 10, -10};
    s.labels(seg.bbox).setTo(id);
    s.segments.push_back(seg);
  }
  return toMessage(s);
}

inline detection_list_t makeDetections() {
  DetectionList list;
  list.utime = 1700000000000000;
  list.seq = 1;
  for (int i = 0; i < 3; ++i) {
    Detection d;
    d.segment_id = i + 1;
    d.method = DetectionMethod::kMultiScale;
    d.raw_score = 0.5f + 0.1f * i;
    d.weight = 0.9f;
    d.score = d.raw_score * d.weight;
    d.box = {10 * i, 5, 30, 40};
    d.centroid = {0.0f, 0.0f, 2.0f};
    list.detections.push_back(d);
  }
  list.best = 2;
  return toMessage(list);
}

/// Evidence of three segments with 5-float embeddings.
inline segment_evidence_list_t makeEvidence() {
  NetworkEvidence e;
  e.utime = 1700000000000000;
  e.seq = 1;
  e.network = "yolox_nano.onnx";
  e.features = "test";
  e.network_ms = 12.5;
  e.num_segments = 4;
  for (int i = 0; i < 3; ++i) {
    SegmentEvidence s;
    s.segment_id = i + 1;
    s.crop = {10 * i - 5, 3, 64, 64};
    s.backpack = 0.1f * i;
    s.handbag = 0.05f;
    s.person = 0.9f;
    s.embedding = {1.0f * i, 2, 3, 4, 5};
    e.segments.push_back(s);
  }
  return toMessage(e);
}

inline status_t makeStatus() {
  status_t s{};
  s.utime = 1700000000000000;
  s.pid = 1;
  s.state = status_t::STATE_OK;
  s.module = "test";
  s.host = "here";
  return s;
}

}  // namespace rgbd::test

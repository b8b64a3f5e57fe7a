#pragma once
// A synthetic frame whose answer is known: a wall at 3 m (unsegmented), box A
// (segment 3) at 1.5 m and box B (segment 7) at 2.0 m, one best detection on B
// and one other hypothesis on A. Label image on the frame grid subsampled by 2.
#include "rgbd/frame_codec.hpp"
#include "rgbd/detection.hpp"
#include "rgbd/segmentation.hpp"

namespace rgbd::viewer::test {

inline constexpr int kWidth = 320, kHeight = 240;
inline const cv::Rect kBoxA(40, 60, 60, 80);    // segment 3, 1.5 m
inline const cv::Rect kBoxB(200, 50, 70, 100);  // segment 7, 2.0 m
inline const cv::Rect kBestBox(190, 40, 90, 120);
inline const cv::Rect kOtherBox(30, 50, 80, 100);
inline const cv::Vec3b kBackground(60, 80, 100);

inline RgbdFrame makeFrame(int64_t seq = 5) {
  RgbdFrame f;
  f.camera.fx = f.camera.fy = 300.0;
  f.camera.cx = 159.5;
  f.camera.cy = 119.5;
  f.camera.width = kWidth;
  f.camera.height = kHeight;
  f.color = cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(kBackground[0], kBackground[1], kBackground[2]));
  f.color(kBoxA).setTo(cv::Scalar(200, 180, 40));
  f.color(kBoxB).setTo(cv::Scalar(40, 160, 200));
  f.depth = cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(3000));
  f.depth(kBoxA).setTo(cv::Scalar(1500));
  f.depth(kBoxB).setTo(cv::Scalar(2000));
  f.seq = seq;
  f.utime = 1000000 + seq;
  f.source = "synthetic";
  return f;
}

inline Segmentation makeSegmentation(const RgbdFrame& f) {
  Segmentation s;
  s.seq = f.seq;
  s.utime = f.utime;
  s.frame_width = kWidth;
  s.frame_height = kHeight;
  s.label_step = 2;
  s.labels = cv::Mat(kHeight / 2, kWidth / 2, CV_16UC1, cv::Scalar(0));
  auto half = [](const cv::Rect& r) { return cv::Rect(r.x / 2, r.y / 2, r.width / 2, r.height / 2); };
  s.labels(half(kBoxA)).setTo(cv::Scalar(3));
  s.labels(half(kBoxB)).setTo(cv::Scalar(7));
  for (auto [id, box, z] : {std::tuple{3, kBoxA, 1.5f}, std::tuple{7, kBoxB, 2.0f}}) {
    Segment seg;
    seg.id = id;
    seg.bbox = box;
    seg.num_points = box.area() / 4;
    seg.centroid = f.camera.backProject(box.x + box.width / 2.0, box.y + box.height / 2.0, z);
    seg.radius = 0.2f;
    s.segments.push_back(seg);
  }
  return s;
}

inline DetectionList makeDetections(const RgbdFrame& f, const Eigen::Vector3f& best_centroid) {
  DetectionList d;
  d.seq = f.seq;
  d.utime = f.utime;
  Detection other;
  other.segment_id = 3;
  other.method = DetectionMethod::kMultiScale;
  other.score = 0.41f;
  other.box = kOtherBox;
  other.centroid = f.camera.backProject(70, 100, 1.5);
  Detection best;
  best.segment_id = 7;
  best.method = DetectionMethod::kTargetScaling;
  best.score = 0.87f;
  best.box = kBestBox;
  best.centroid = best_centroid;
  d.detections = {other, best};
  d.best = 1;
  return d;
}

}  // namespace rgbd::viewer::test

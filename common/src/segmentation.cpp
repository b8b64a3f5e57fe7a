#include "rgbd/segmentation.hpp"

#include "rgbd/label_codec.hpp"
#include "rgbd/segment_list_t.hpp"

namespace rgbd {

segment_list_t toMessage(const Segmentation& s, int label_zlib_level) {
  segment_list_t msg;
  msg.utime = s.utime;
  msg.seq = s.seq;
  msg.frame_width = s.frame_width;
  msg.frame_height = s.frame_height;
  msg.segment_mode = s.paper_mode ? segment_list_t::MODE_PAPER : segment_list_t::MODE_FAST;
  msg.num_segments = static_cast<int32_t>(s.segments.size());
  for (const Segment& seg : s.segments) {
    segment_t m;
    m.id = seg.id;
    m.num_points = seg.num_points;
    for (int i = 0; i < 3; ++i) {
      m.centroid[i] = seg.centroid[i];
      m.extent[i] = seg.extent[i];
      m.mean_lab[i] = seg.mean_lab[i];
    }
    m.radius = seg.radius;
    m.support_height = seg.support_height;
    m.bbox_x = seg.bbox.x;
    m.bbox_y = seg.bbox.y;
    m.bbox_width = seg.bbox.width;
    m.bbox_height = seg.bbox.height;
    msg.segments.push_back(m);
  }
  cv::Mat labels = s.labels;
  if (labels.empty()) labels = cv::Mat::zeros((s.frame_height + s.label_step - 1) / s.label_step,
                                              (s.frame_width + s.label_step - 1) / s.label_step, CV_16UC1);
  encodeLabels(labels, s.label_step, label_zlib_level, msg);
  return msg;
}

Segmentation fromMessage(const segment_list_t& msg) {
  Segmentation s;
  s.utime = msg.utime;
  s.seq = msg.seq;
  s.frame_width = msg.frame_width;
  s.frame_height = msg.frame_height;
  s.paper_mode = msg.segment_mode == segment_list_t::MODE_PAPER;
  s.label_step = msg.label_step;
  s.labels = decodeLabels(msg);
  for (const segment_t& m : msg.segments) {
    Segment seg;
    seg.id = m.id;
    seg.num_points = m.num_points;
    seg.centroid = {m.centroid[0], m.centroid[1], m.centroid[2]};
    seg.extent = {m.extent[0], m.extent[1], m.extent[2]};
    seg.mean_lab = {m.mean_lab[0], m.mean_lab[1], m.mean_lab[2]};
    seg.radius = m.radius;
    seg.support_height = m.support_height;
    seg.bbox = {m.bbox_x, m.bbox_y, m.bbox_width, m.bbox_height};
    s.segments.push_back(seg);
  }
  return s;
}

}  // namespace rgbd

#include "rgbd/detection.hpp"

#include "rgbd/detection_list_t.hpp"

namespace rgbd {

std::string methodName(DetectionMethod method) {
  switch (method) {
    case DetectionMethod::kImageOnly: return "image-only";
    case DetectionMethod::kMultiScale: return "multi-scale";
    case DetectionMethod::kSingleScale: return "single-scale";
    case DetectionMethod::kTargetScaling: return "target-scaling";
    case DetectionMethod::kWhitenedHog: return "whitened-hog";
  }
  return "method-" + std::to_string(static_cast<int>(method));
}

detection_list_t toMessage(const DetectionList& list) {
  detection_list_t msg;
  msg.utime = list.utime;
  msg.seq = list.seq;
  msg.best = list.best;
  msg.num_detections = static_cast<int32_t>(list.detections.size());
  for (const Detection& d : list.detections) {
    detection_t m;
    m.segment_id = d.segment_id;
    m.method = static_cast<int8_t>(d.method);
    m.score = d.score;
    m.raw_score = d.raw_score;
    m.weight = d.weight;
    m.template_index = d.template_index;
    m.template_scale = d.template_scale;
    m.box_x = d.box.x;
    m.box_y = d.box.y;
    m.box_width = d.box.width;
    m.box_height = d.box.height;
    const cv::Point2f c = d.center();
    m.center_u = c.x;
    m.center_v = c.y;
    for (int i = 0; i < 3; ++i) m.centroid[i] = d.centroid[i];
    msg.detections.push_back(m);
  }
  return msg;
}

DetectionList fromMessage(const detection_list_t& msg) {
  DetectionList list;
  list.utime = msg.utime;
  list.seq = msg.seq;
  list.best = msg.best;
  for (const detection_t& m : msg.detections) {
    Detection d;
    d.segment_id = m.segment_id;
    d.method = static_cast<DetectionMethod>(m.method);
    d.score = m.score;
    d.raw_score = m.raw_score;
    d.weight = m.weight;
    d.template_index = m.template_index;
    d.template_scale = m.template_scale;
    d.box = {m.box_x, m.box_y, m.box_width, m.box_height};
    d.centroid = {m.centroid[0], m.centroid[1], m.centroid[2]};
    list.detections.push_back(d);
  }
  return list;
}

}  // namespace rgbd

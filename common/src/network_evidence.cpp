#include "rgbd/network_evidence.hpp"

#include <stdexcept>

#include "rgbd/segment_evidence_list_t.hpp"

namespace rgbd {

const SegmentEvidence* NetworkEvidence::find(int segment_id) const {
  for (const SegmentEvidence& s : segments)
    if (s.segment_id == segment_id) return &s;
  return nullptr;
}

segment_evidence_list_t toMessage(const NetworkEvidence& e) {
  segment_evidence_list_t m;
  m.utime = e.utime;
  m.seq = e.seq;
  m.network_ms = static_cast<float>(e.network_ms);
  m.num_segments = e.num_segments;
  m.num_evidence = static_cast<int32_t>(e.segments.size());
  m.embedding_length = e.segments.empty() ? 0 : static_cast<int32_t>(e.segments.front().embedding.size());
  m.network = e.network;
  m.features = e.features;
  for (const SegmentEvidence& s : e.segments) {
    if (static_cast<int32_t>(s.embedding.size()) != m.embedding_length)
      throw std::invalid_argument("segment " + std::to_string(s.segment_id) + "'s embedding has " +
                                  std::to_string(s.embedding.size()) + " values, the first segment's " +
                                  std::to_string(m.embedding_length));
    segment_evidence_t v;
    v.segment_id = s.segment_id;
    v.crop_x = s.crop.x;
    v.crop_y = s.crop.y;
    v.crop_side = s.crop.width;
    v.backpack = s.backpack;
    v.handbag = s.handbag;
    v.suitcase = s.suitcase;
    v.person = s.person;
    m.evidence.push_back(v);
    m.embeddings.push_back(s.embedding);
  }
  return m;
}

NetworkEvidence fromMessage(const segment_evidence_list_t& m) {
  NetworkEvidence e;
  e.utime = m.utime;
  e.seq = m.seq;
  e.network_ms = m.network_ms;
  e.num_segments = m.num_segments;
  e.network = m.network;
  e.features = m.features;
  for (size_t i = 0; i < m.evidence.size(); ++i) {
    const segment_evidence_t& v = m.evidence[i];
    SegmentEvidence s;
    s.segment_id = v.segment_id;
    s.crop = cv::Rect(v.crop_x, v.crop_y, v.crop_side, v.crop_side);
    s.backpack = v.backpack;
    s.handbag = v.handbag;
    s.suitcase = v.suitcase;
    s.person = v.person;
    if (i < m.embeddings.size()) s.embedding = m.embeddings[i];
    e.segments.push_back(std::move(s));
  }
  return e;
}

}  // namespace rgbd

#include "rgbd/message_validation.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace rgbd {
namespace {

bool finite(float v) { return std::isfinite(v); }

// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
// Text fields travel on to JSON summaries and terminals, which reject anything else.
bool isUtf8(const std::string& s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const size_t n = s.size();
  for (size_t i = 0; i < n;) {
    const unsigned c = p[i];
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c < 0x80) { ++i; continue; }
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c == 0xE0) { len = 3; lo = 0xA0; }
    else if (c == 0xED) { len = 3; hi = 0x9F; }
    else if (c >= 0xE1 && c <= 0xEF) len = 3;
    else if (c == 0xF0) { len = 4; lo = 0x90; }
    else if (c == 0xF4) { len = 4; hi = 0x8F; }
    else if (c >= 0xF1 && c <= 0xF3) len = 4;
    else return false;
    if (i + len > n || p[i + 1] < lo || p[i + 1] > hi) return false;
    for (size_t k = 2; k < len; ++k)
      if (p[i + k] < 0x80 || p[i + k] > 0xBF) return false;
    i += len;
  }
  return true;
}
bool finite3(const float v[3]) { return finite(v[0]) && finite(v[1]) && finite(v[2]); }

std::string checkImageSize(int32_t w, int32_t h, const char* what) {
  if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide)
    return std::string(what) + " size " + std::to_string(w) + "x" + std::to_string(h) + " is out of range 1.." +
           std::to_string(kMaxImageSide);
  return "";
}

std::string checkCamera(const camera_intrinsics_t& c) {
  if (!(std::isfinite(c.fx) && c.fx > 0 && std::isfinite(c.fy) && c.fy > 0))
    return "camera focal length is not positive";
  if (!std::isfinite(c.cx) || !std::isfinite(c.cy)) return "camera principal point is not finite";
  return "";
}

// Big-endian reads of the fixed prefix of an encoded message (after the 8-byte fingerprint).
int32_t readI32(const uint8_t* p) {
  return static_cast<int32_t>((uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]));
}

std::string checkBulk(const uint8_t* data, size_t size, size_t prefix, const char* type,
                      std::initializer_list<std::pair<size_t, size_t>> count_offsets_and_element_sizes) {
  if (size < prefix) return std::string("truncated ") + type + " (" + std::to_string(size) + " bytes)";
  long long need = 0;
  for (auto [offset, element_size] : count_offsets_and_element_sizes) {
    const int32_t count = readI32(data + offset);
    if (count < 0) return std::string(type) + " declares a negative array size " + std::to_string(count);
    need += static_cast<long long>(count) * static_cast<long long>(element_size);
  }
  if (need > static_cast<long long>(size - prefix))
    return std::string(type) + " declares " + std::to_string(need) + " bytes of arrays but carries " +
           std::to_string(size - prefix);
  return "";
}

// LCM strings are an int32 length (including the NUL) and the bytes; LCM
// 1.3.1 does not reject a negative length before allocating. Returns the
// offset after the string, or 0 with `reason` set.
size_t checkString(const uint8_t* data, size_t size, size_t offset, const char* type, const char* field,
                   std::string& reason) {
  if (offset + 4 > size) {
    reason = std::string("truncated ") + type + " at " + field;
    return 0;
  }
  const int32_t len = readI32(data + offset);
  if (len < 1 || static_cast<size_t>(len) > size - offset - 4) {
    reason = std::string(type) + " declares a " + field + " string of " + std::to_string(len) + " bytes";
    return 0;
  }
  return offset + 4 + static_cast<size_t>(len);
}

}  // namespace

// Offsets of the count fields in the encoding (fingerprint included); test/common checks
// them against real encodings, so a change to a .lcm file that moves them fails a test.
template <>
std::string checkDeclaredSizes<frame_t>(const uint8_t* data, size_t size) {
  std::string reason = checkBulk(data, size, 74, "frame_t", {{66, 1}, {70, 1}});
  if (reason.empty()) checkString(data, size, 74, "frame_t", "source", reason);
  return reason;
}
template <>
std::string checkDeclaredSizes<point_cloud_t>(const uint8_t* data, size_t size) {
  // num_points: z + rgb; num_xy: x + y; num_normals: 3 floats; num_packed_normals: 3 int16.
  return checkBulk(data, size, 94, "point_cloud_t", {{78, 8}, {82, 8}, {86, 12}, {90, 6}});
}
template <>
std::string checkDeclaredSizes<segment_list_t>(const uint8_t* data, size_t size) {
  return checkBulk(data, size, 54, "segment_list_t", {{50, 68}, {46, 1}});
}
template <>
std::string checkDeclaredSizes<detection_list_t>(const uint8_t* data, size_t size) {
  return checkBulk(data, size, 32, "detection_list_t", {{28, 61}});
}
template <>
std::string checkDeclaredSizes<segment_evidence_list_t>(const uint8_t* data, size_t size) {
  // num_evidence at 32, embedding_length at 36; the strings, then 32 bytes an evidence and its row.
  std::string reason = checkBulk(data, size, 40, "segment_evidence_list_t", {{32, 32}});
  if (!reason.empty()) return reason;
  const int32_t n = readI32(data + 32), length = readI32(data + 36);
  if (length < 0 || length > kMaxEmbeddingLength)
    return "segment_evidence_list_t declares embeddings of " + std::to_string(length) + " floats";
  size_t offset = 40;
  for (const char* field : {"network", "features"})
    if ((offset = checkString(data, size, offset, "segment_evidence_list_t", field, reason)) == 0) return reason;
  const long long need = static_cast<long long>(n) * (32 + 4LL * length);
  if (need > static_cast<long long>(size - offset))
    return "segment_evidence_list_t declares " + std::to_string(need) + " bytes of arrays but carries " +
           std::to_string(size - offset);
  return "";
}
template <>
std::string checkDeclaredSizes<status_t>(const uint8_t* data, size_t size) {
  std::string reason;
  size_t offset = 73;  // fingerprint + the fixed fields before `module`
  for (const char* field : {"module", "host", "last_error"})
    if ((offset = checkString(data, size, offset, "status_t", field, reason)) == 0) return reason;
  return "";
}

std::string validate(const frame_t& m) {
  if (auto r = checkImageSize(m.width, m.height, "frame"); !r.empty()) return r;
  if (auto r = checkCamera(m.camera); !r.empty()) return r;
  if (m.seq < 0) return "negative sequence number " + std::to_string(m.seq);
  if (m.utime < 0) return "negative capture time " + std::to_string(m.utime);
  if (!isUtf8(m.source)) return "frame source is not UTF-8 text";
  const long long pixels = static_cast<long long>(m.width) * m.height;
  if (static_cast<size_t>(m.color_size) != m.color_data.size() ||
      static_cast<size_t>(m.depth_size) != m.depth_data.size())
    return "declared sizes disagree with the data";
  switch (m.color_encoding) {
    case frame_t::COLOR_RGB8:
      if (m.color_size != pixels * 3)
        return "raw colour has " + std::to_string(m.color_size) + " bytes, " + std::to_string(m.width) + "x" +
               std::to_string(m.height) + "x3 = " + std::to_string(pixels * 3) + " expected";
      break;
    case frame_t::COLOR_JPEG:
      if (m.color_size < 4 || m.color_data[0] != 0xFF || m.color_data[1] != 0xD8)
        return "colour is not a JPEG stream";
      break;
    default:
      return "unknown colour encoding " + std::to_string(m.color_encoding);
  }
  switch (m.depth_encoding) {
    case frame_t::DEPTH_U16_MM:
      if (m.depth_size != pixels * 2)
        return "raw depth has " + std::to_string(m.depth_size) + " bytes, " + std::to_string(m.width) + "x" +
               std::to_string(m.height) + "x2 = " + std::to_string(pixels * 2) + " expected";
      break;
    case frame_t::DEPTH_U16_MM_ZLIB:
      if (m.depth_size < 2) return "zlib depth is empty";
      break;
    case frame_t::DEPTH_U16_MM_ZSTD:
      if (m.depth_size < 9) return "zstd depth is shorter than a Zstandard frame";  // 4 magic + 2 header + 3 block
      break;
    default:
      return "unknown depth encoding " + std::to_string(m.depth_encoding);
  }
  return "";
}

std::string validate(const point_cloud_t& m) {
  if (auto r = checkImageSize(m.frame_width, m.frame_height, "source frame"); !r.empty()) return r;
  if (auto r = checkCamera(m.camera); !r.empty()) return r;
  if (m.seq < 0) return "negative sequence number " + std::to_string(m.seq);
  if (m.filter_mode != point_cloud_t::MODE_FAST && m.filter_mode != point_cloud_t::MODE_PAPER)
    return "unknown filter mode " + std::to_string(m.filter_mode);
  if (m.width < 0 || m.height < 0) return "negative cloud size";
  if (static_cast<long long>(m.width) * m.height != m.num_points)
    return "cloud is " + std::to_string(m.width) + "x" + std::to_string(m.height) + " but has " +
           std::to_string(m.num_points) + " points";
  const bool organized = m.height > 1;
  if (m.encoding == point_cloud_t::ENCODING_FLOAT) {
    if (m.num_xy != m.num_points)
      return "float cloud has " + std::to_string(m.num_xy) + " x/y values for " + std::to_string(m.num_points) + " points";
    if (m.num_normals != 0 && m.num_normals != m.num_points)
      return "cloud has " + std::to_string(m.num_normals) + " normals for " + std::to_string(m.num_points) + " points";
    if (m.num_packed_normals != 0) return "float cloud carries packed normals";
  } else if (m.encoding == point_cloud_t::ENCODING_GRID) {
    if (!organized) return "grid-encoded cloud must be organized (height > 1)";
    if (m.num_xy != 0 || m.num_normals != 0) return "grid-encoded cloud carries x/y or float normals";
    if (m.num_packed_normals != 0 && m.num_packed_normals != m.num_points)
      return "cloud has " + std::to_string(m.num_packed_normals) + " normals for " + std::to_string(m.num_points) +
             " points";
  } else {
    return "unknown cloud encoding " + std::to_string(m.encoding);
  }
  if (organized) {
    if (m.grid_step < 1) return "organized cloud needs grid_step >= 1, got " + std::to_string(m.grid_step);
    const int expected_w = (m.frame_width + m.grid_step - 1) / m.grid_step;
    const int expected_h = (m.frame_height + m.grid_step - 1) / m.grid_step;
    if (m.width != expected_w || m.height != expected_h)
      return "organized cloud " + std::to_string(m.width) + "x" + std::to_string(m.height) + " does not match frame " +
             std::to_string(m.frame_width) + "x" + std::to_string(m.frame_height) + " at step " +
             std::to_string(m.grid_step);
  } else if (m.grid_step != 0) {
    return "unorganized cloud must have grid_step 0, got " + std::to_string(m.grid_step);
  }
  // The grid encoding's points, first in one branch-free sweep (a flag, vectorised); only a
  // message that fails it is searched for the point to name.
  bool grid_points_fine = m.num_xy == 0 && organized;
  if (grid_points_fine) {
    uint32_t bad = 0;
    for (int i = 0; i < m.num_points; ++i)
      bad |= (static_cast<uint32_t>(m.rgb[i]) >> 24) | static_cast<uint32_t>(std::isinf(m.z[i]));
    grid_points_fine = bad == 0;
  }
  for (int i = 0; !grid_points_fine && i < m.num_points; ++i) {
    const bool any_nan = std::isnan(m.z[i]) || (m.num_xy && (std::isnan(m.x[i]) || std::isnan(m.y[i])));
    if (any_nan && !organized) return "unorganized cloud has a NaN at point " + std::to_string(i);
    if (std::isinf(m.z[i]) || (m.num_xy && (std::isinf(m.x[i]) || std::isinf(m.y[i]))))
      return "point " + std::to_string(i) + " is infinite";
    if ((static_cast<uint32_t>(m.rgb[i]) >> 24) != 0) return "colour of point " + std::to_string(i) + " is not 0x00RRGGBB";
  }
  for (int i = 0; i < m.num_normals; ++i) {
    const float nx = m.normal_x[i], ny = m.normal_y[i], nz = m.normal_z[i];
    if (std::isnan(nx) || std::isnan(ny) || std::isnan(nz)) continue;
    const float n2 = nx * nx + ny * ny + nz * nz;
    if (!(std::fabs(n2 - 1.0f) < 0.02f)) return "normal " + std::to_string(i) + " is not a unit vector";
  }
  for (int i = 0; i < m.num_packed_normals; ++i) {
    const int16_t nx = m.packed_normal_x[i], ny = m.packed_normal_y[i], nz = m.packed_normal_z[i];
    if (nx == -32768 || ny == -32768 || nz == -32768) continue;  // unknown
    const float fx = nx / 32767.0f, fy = ny / 32767.0f, fz = nz / 32767.0f;
    const float n2 = fx * fx + fy * fy + fz * fz;
    if (!(std::fabs(n2 - 1.0f) < 0.02f)) return "normal " + std::to_string(i) + " is not a unit vector";
  }
  return "";
}

std::string validate(const segment_list_t& m) {
  if (auto r = checkImageSize(m.frame_width, m.frame_height, "source frame"); !r.empty()) return r;
  if (m.seq < 0) return "negative sequence number " + std::to_string(m.seq);
  if (m.segment_mode != segment_list_t::MODE_FAST && m.segment_mode != segment_list_t::MODE_PAPER)
    return "unknown segment mode " + std::to_string(m.segment_mode);
  // Bounded, and the rounding up in 64 bits: a step near INT32_MAX overflowed the sum and
  // matched a negative label size (found by fuzz_messages; cv::Mat then threw on it).
  if (m.label_step < 1 || m.label_step > kMaxImageSide)
    return "label_step must be in 1.." + std::to_string(kMaxImageSide) + ", got " + std::to_string(m.label_step);
  if (m.label_width != (int64_t{m.frame_width} + m.label_step - 1) / m.label_step ||
      m.label_height != (int64_t{m.frame_height} + m.label_step - 1) / m.label_step)
    return "label image " + std::to_string(m.label_width) + "x" + std::to_string(m.label_height) +
           " does not match frame " + std::to_string(m.frame_width) + "x" + std::to_string(m.frame_height) +
           " at step " + std::to_string(m.label_step);
  if (static_cast<size_t>(m.label_size) != m.label_data.size() ||
      static_cast<size_t>(m.num_segments) != m.segments.size())
    return "declared sizes disagree with the data";
  switch (m.label_encoding) {
    case segment_list_t::LABELS_U16:
      if (m.label_size != static_cast<long long>(m.label_width) * m.label_height * 2)
        return "raw label image has " + std::to_string(m.label_size) + " bytes, expected " +
               std::to_string(static_cast<long long>(m.label_width) * m.label_height * 2);
      break;
    case segment_list_t::LABELS_U16_ZLIB:
      if (m.label_size < 2) return "zlib label image is empty";
      break;
    default:
      return "unknown label encoding " + std::to_string(m.label_encoding);
  }
  std::set<int32_t> ids;
  for (const segment_t& s : m.segments) {
    const std::string which = "segment " + std::to_string(s.id);
    if (s.id < 1 || s.id > 65535) return "segment id " + std::to_string(s.id) + " is out of range 1..65535";
    if (!ids.insert(s.id).second) return "segment id " + std::to_string(s.id) + " appears twice";
    if (s.num_points < 1) return which + " has no points";
    if (!finite3(s.centroid)) return which + " centroid is not finite";
    if (!finite(s.radius) || s.radius < 0) return which + " radius is not a non-negative number";
    if (!finite3(s.extent) || s.extent[0] < 0 || s.extent[1] < 0 || s.extent[2] < 0)
      return which + " extent is not non-negative";
    if (std::isinf(s.support_height)) return which + " support height is infinite";
    if (!finite3(s.mean_lab)) return which + " mean colour is not finite";
    if (s.bbox_width < 1 || s.bbox_height < 1 || s.bbox_x < 0 || s.bbox_y < 0 ||
        static_cast<long long>(s.bbox_x) + s.bbox_width > m.frame_width ||
        static_cast<long long>(s.bbox_y) + s.bbox_height > m.frame_height)
      return which + " box (" + std::to_string(s.bbox_x) + "," + std::to_string(s.bbox_y) + " " +
             std::to_string(s.bbox_width) + "x" + std::to_string(s.bbox_height) + ") lies outside the frame";
  }
  return "";
}

std::string validate(const detection_list_t& m) {
  if (m.seq < 0) return "negative sequence number " + std::to_string(m.seq);
  if (static_cast<size_t>(m.num_detections) != m.detections.size()) return "declared sizes disagree with the data";
  if (m.best < -1 || m.best >= m.num_detections)
    return "best index " + std::to_string(m.best) + " is outside -1.." + std::to_string(m.num_detections - 1);
  for (size_t i = 0; i < m.detections.size(); ++i) {
    const detection_t& d = m.detections[i];
    const std::string which = "detection " + std::to_string(i);
    if (d.method < detection_t::METHOD_IMAGE_ONLY || d.method > kLastDetectionMethod)
      return which + " has unknown method " + std::to_string(d.method);
    if (d.segment_id < 0) return which + " has a negative segment id";
    if (!finite(d.score) || !finite(d.raw_score) || !finite(d.weight) || !finite(d.template_scale))
      return which + " has a score that is not finite";
    if (d.weight < 0 || d.weight > 1.0f + 1e-6f) return which + " weight is outside [0, 1]";
    if (d.box_width < 1 || d.box_height < 1) return which + " box is empty";
    if (!finite(d.center_u) || !finite(d.center_v)) return which + " centre is not finite";
    if (d.template_index < 0) return which + " has a negative template index";
  }
  return "";
}

std::string validate(const segment_evidence_list_t& m) {
  if (m.seq < 0) return "negative sequence number " + std::to_string(m.seq);
  if (!isUtf8(m.network) || !isUtf8(m.features)) return "evidence with a network or features name that is not UTF-8 text";
  if (!finite(m.network_ms) || m.network_ms < 0) return "network time is not a non-negative number";
  if (static_cast<size_t>(m.num_evidence) != m.evidence.size() || m.embeddings.size() != m.evidence.size())
    return "declared sizes disagree with the data";
  if (m.num_segments < m.num_evidence) return "more evidence than segments";
  std::set<int32_t> ids;
  for (size_t i = 0; i < m.evidence.size(); ++i) {
    const segment_evidence_t& v = m.evidence[i];
    const std::string which = "evidence " + std::to_string(i);
    if (v.segment_id < 1 || !ids.insert(v.segment_id).second) return which + " has a bad or repeated segment id";
    if (v.crop_side < 1 || std::abs(v.crop_x) > kMaxImageSide || std::abs(v.crop_y) > kMaxImageSide ||
        v.crop_side > 4 * kMaxImageSide)
      return which + " crop is empty or out of range";
    for (float p : {v.backpack, v.handbag, v.suitcase, v.person})
      if (!finite(p) || p < 0 || p > 1) return which + " has a class score outside [0, 1]";
    if (static_cast<int32_t>(m.embeddings[i].size()) != m.embedding_length) return which + " embedding has the wrong length";
    for (float x : m.embeddings[i])
      if (!finite(x)) return which + " embedding is not finite";
  }
  return "";
}

std::string validate(const status_t& m) {
  if (!isUtf8(m.module) || !isUtf8(m.host) || !isUtf8(m.last_error))
    return "status with a module, host or last_error that is not UTF-8 text";
  if (m.module.empty()) return "status without a module name";
  if (m.state < status_t::STATE_OK || m.state > status_t::STATE_STOPPING)
    return "unknown module state " + std::to_string(m.state);
  for (float v : {m.input_hz, m.output_hz, m.latency_ms, m.latency_max_ms, m.age_ms})
    if (!finite(v) || v < 0) return "status of " + m.module + " has a rate or latency that is not a non-negative number";
  if (m.received < 0 || m.published < 0 || m.dropped < 0 || m.rejected < 0)
    return "status of " + m.module + " has a negative counter";
  return "";
}

}  // namespace rgbd

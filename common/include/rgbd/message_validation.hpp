#pragma once
// Decoding and validation of the project's messages. Every function returns
// a reason ("" when the message is good) instead of throwing or crashing, so
// a node can count and drop a malformed message and keep running.
#include <cstddef>
#include <string>

#include "rgbd/detection_list_t.hpp"
#include "rgbd/frame_t.hpp"
#include "rgbd/point_cloud_t.hpp"
#include "rgbd/segment_evidence_list_t.hpp"
#include "rgbd/segment_list_t.hpp"
#include "rgbd/status_t.hpp"

namespace rgbd {

/// The highest detection_t::METHOD_* value this build knows; raise it with each new method.
constexpr int8_t kLastDetectionMethod = detection_t::METHOD_WHITENED_HOG;

/// Largest image side accepted anywhere (pixels): bigger claims are malformed, not sensors.
constexpr int kMaxImageSide = 8192;
/// Longest per-segment embedding accepted (floats) in a segment_evidence_list_t.
constexpr int kMaxEmbeddingLength = 4096;

std::string validate(const frame_t& msg);
std::string validate(const point_cloud_t& msg);
std::string validate(const segment_list_t& msg);
std::string validate(const detection_list_t& msg);
std::string validate(const segment_evidence_list_t& msg);
std::string validate(const status_t& msg);

/// The declared bulk sizes of an encoded message, read before decoding so that a
/// corrupt count cannot make the decoder allocate gigabytes. "" when they fit `size`.
template <class T>
std::string checkDeclaredSizes(const uint8_t* data, size_t size);

/// Decodes an LCM-encoded T from `data` and validates it. Returns "" on success,
/// else a one-line reason (fingerprint mismatch, truncation, bad sizes, bad values).
template <class T>
std::string decodeAndValidate(const void* data, size_t size, T& out) {
  const auto* bytes = static_cast<const uint8_t*>(data);
  if (size < 8) return "message of " + std::to_string(size) + " bytes is shorter than an LCM fingerprint";
  int64_t hash = 0;
  for (int i = 0; i < 8; ++i) hash = static_cast<int64_t>((static_cast<uint64_t>(hash) << 8) | bytes[i]);
  if (hash != T::getHash()) return std::string("fingerprint is not that of rgbd.") + T::getTypeName();
  std::string reason = checkDeclaredSizes<T>(bytes, size);
  if (!reason.empty()) return reason;
  int used = -1;
  try {
    used = out.decode(data, 0, static_cast<int>(size));
  } catch (const std::exception& e) {
    return std::string("undecodable: ") + e.what();
  }
  if (used < 0) return "truncated or malformed encoding (" + std::to_string(size) + " bytes)";
  if (static_cast<size_t>(used) != size)
    return std::to_string(size - static_cast<size_t>(used)) + " bytes after the end of the message";
  return validate(out);
}

}  // namespace rgbd

// The .oni recordings' records: OpenNI 2.2 plays no frame of a recording whose
// nodes lack the xnCropping property, so the source patches a copy (see addOniCropping).
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "rgbd/capture/sources.hpp"

namespace rgbd::capture {
namespace {

// ---- .oni records (OpenNI 1.x file format, which OpenNI2 still writes) -----
// File header: "NI10", version (8 bytes), max timestamp (8), max node id (4) = 24 bytes.
// Record header: "NIR\0", type, node id, fields size, payload size (uint32 each), undo position (uint64).
constexpr size_t kOniHeader = 24, kRecordHeader = 28;
constexpr uint32_t kRecIntProperty = 3, kRecGeneralProperty = 6, kRecNodeAdded = 13, kRecEnd = 11;

struct OniRecord {
  size_t offset;
  uint32_t type, node, fields, payload;
  std::string name;  // property name for property records
};

std::vector<OniRecord> scanOni(const std::string& bytes, const std::string& path) {
  if (bytes.size() < kOniHeader || bytes.compare(0, 4, "NI10") != 0)
    throw SourceError("'" + path + "' is not an ONI recording (no NI10 header)");
  std::vector<OniRecord> out;
  size_t pos = kOniHeader;
  while (pos + kRecordHeader <= bytes.size()) {
    if (bytes.compare(pos, 4, std::string("NIR\0", 4)) != 0) break;
    OniRecord r{};
    r.offset = pos;
    std::memcpy(&r.type, &bytes[pos + 4], 4);
    std::memcpy(&r.node, &bytes[pos + 8], 4);
    std::memcpy(&r.fields, &bytes[pos + 12], 4);
    std::memcpy(&r.payload, &bytes[pos + 16], 4);
    if (r.fields < kRecordHeader || pos + r.fields + r.payload > bytes.size()) break;
    if ((r.type == kRecIntProperty || r.type == kRecGeneralProperty) && r.fields >= kRecordHeader + 4) {
      uint32_t len = 0;
      std::memcpy(&len, &bytes[pos + kRecordHeader], 4);
      if (len > 0 && kRecordHeader + 4 + len <= r.fields) r.name.assign(&bytes[pos + kRecordHeader + 4], len - 1);
    }
    out.push_back(r);
    if (r.type == kRecEnd) break;
    pos += r.fields + r.payload;
  }
  return out;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SourceError("cannot read '" + path + "'");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Whether each node of the recording has its xnCropping property.
std::map<uint32_t, bool> croppedNodes(const std::vector<OniRecord>& records) {
  std::map<uint32_t, bool> cropped;
  for (const OniRecord& r : records) {
    if (r.type == kRecNodeAdded) cropped.emplace(r.node, false);
    if (r.type == kRecGeneralProperty && r.name == "xnCropping") cropped[r.node] = true;
  }
  return cropped;
}

}  // namespace

bool oniHasCropping(const std::string& path) {
  const std::string bytes = readAll(path);
  for (const auto& [node, has] : croppedNodes(scanOni(bytes, path)))
    if (!has) return false;
  return true;
}

int addOniCropping(const std::string& path) {
  std::string bytes = readAll(path);
  const std::vector<OniRecord> records = scanOni(bytes, path);
  std::map<uint32_t, bool> cropped = croppedNodes(records);
  int patched = 0;
  for (const OniRecord& r : records) {
    if (r.type != kRecIntProperty || r.name != "xnIsGenerating" || cropped[r.node]) continue;
    // Same size: 28 + (4 + 15 "xnIsGenerating\0") + 4 + 8 = 28 + (4 + 11 "xnCropping\0") + 4 + 12.
    struct {
      int32_t enabled = 0;
      uint16_t x = 0, y = 0, w = 0, h = 0;
    } crop;
    static_assert(sizeof(crop) == 12, "XnCropping is 12 bytes");
    std::string rec(kRecordHeader, '\0');
    std::memcpy(&rec[0], "NIR\0", 4);
    const uint32_t head[4] = {kRecGeneralProperty, r.node, r.fields, 0};
    std::memcpy(&rec[4], head, sizeof(head));
    std::memcpy(&rec[20], &bytes[r.offset + 20], 8);  // keep the undo position
    const uint32_t name_len = 11, data_len = 12;
    rec.append(reinterpret_cast<const char*>(&name_len), 4);
    rec.append("xnCropping\0", 11);
    rec.append(reinterpret_cast<const char*>(&data_len), 4);
    rec.append(reinterpret_cast<const char*>(&crop), sizeof(crop));
    if (rec.size() != r.fields || r.payload != 0)
      throw SourceError("'" + path + "': unexpected xnIsGenerating record layout; cannot add xnCropping");
    bytes.replace(r.offset, rec.size(), rec);
    cropped[r.node] = true;
    ++patched;
  }
  for (const auto& [node, has] : cropped)
    if (!has) throw SourceError("'" + path + "': node " + std::to_string(node) + " lacks xnCropping and has no record to carry it");
  if (patched > 0) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw SourceError("cannot rewrite '" + path + "'");
  }
  return patched;
}

}  // namespace rgbd::capture

#include "rgbd/compression.hpp"

#include <zlib.h>

#include <string>

namespace rgbd {

std::vector<uint8_t> zlibCompress(const uint8_t* data, size_t size, int level) {
  if (level < -1 || level > 9) throw CodecError("zlib level must be -1..9, got " + std::to_string(level));
  uLongf bound = compressBound(static_cast<uLong>(size));
  std::vector<uint8_t> out(bound);
  int rc = compress2(out.data(), &bound, data, static_cast<uLong>(size), level);
  if (rc != Z_OK) throw CodecError("zlib compress failed: code " + std::to_string(rc));
  out.resize(bound);
  return out;
}

std::vector<uint8_t> zlibDecompress(const uint8_t* data, size_t size, size_t expected_size) {
  std::vector<uint8_t> out(expected_size);
  zlibDecompressInto(data, size, out.data(), expected_size);
  return out;
}

void zlibDecompressInto(const uint8_t* data, size_t size, uint8_t* out, size_t expected_size) {
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) throw CodecError("zlib inflateInit failed");
  zs.next_in = const_cast<Bytef*>(data);
  zs.avail_in = static_cast<uInt>(size);
  zs.next_out = out;
  zs.avail_out = static_cast<uInt>(expected_size);
  int rc = inflate(&zs, Z_FINISH);
  size_t produced = zs.total_out;
  inflateEnd(&zs);
  if (rc == Z_STREAM_END && produced == expected_size) return;
  if (rc == Z_BUF_ERROR || (rc == Z_OK && produced == expected_size))
    throw CodecError("zlib data expands to more than the expected " + std::to_string(expected_size) + " bytes");
  if (rc == Z_STREAM_END)
    throw CodecError("zlib data expands to " + std::to_string(produced) + " bytes, expected " +
                     std::to_string(expected_size));
  throw CodecError(std::string("zlib data is corrupt: ") + (zs.msg ? zs.msg : "code " + std::to_string(rc)));
}

}  // namespace rgbd

#include "rgbd/compression.hpp"

#include <zlib.h>
#include <zstd.h>
#include <zstd_errors.h>

#include <algorithm>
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

std::vector<uint8_t> zstdCompress(const uint8_t* data, size_t size, int level) {
  if (level < 1 || level > 19) throw CodecError("zstd level must be 1..19, got " + std::to_string(level));
  std::vector<uint8_t> out(ZSTD_compressBound(size));
  const size_t n = ZSTD_compress(out.data(), out.size(), data, size, level);
  if (ZSTD_isError(n)) throw CodecError(std::string("zstd compress failed: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

void zstdDecompressInto(const uint8_t* data, size_t size, uint8_t* out, size_t expected_size) {
  // The frame header's content size, when present, is checked first: a frame that says it
  // is larger never writes past `out` (ZSTD_decompress would stop, but name a vaguer error).
  const unsigned long long declared = ZSTD_getFrameContentSize(data, size);
  if (declared == ZSTD_CONTENTSIZE_ERROR) throw CodecError("zstd data is not a Zstandard frame");
  if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != expected_size)
    throw CodecError("zstd data expands to " + std::to_string(declared) + " bytes, expected " +
                     std::to_string(expected_size));
  const size_t n = ZSTD_decompress(out, expected_size, data, size);
  if (ZSTD_isError(n)) {
    if (ZSTD_getErrorCode(n) == ZSTD_error_dstSize_tooSmall)
      throw CodecError("zstd data expands to more than the expected " + std::to_string(expected_size) + " bytes");
    throw CodecError(std::string("zstd data is corrupt: ") + ZSTD_getErrorName(n));
  }
  if (n != expected_size)
    throw CodecError("zstd data expands to " + std::to_string(n) + " bytes, expected " + std::to_string(expected_size));
}

namespace {
constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
int base64Value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}
}  // namespace

std::string base64Encode(const std::vector<uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = static_cast<uint32_t>(bytes[i]) << 16;
    if (n > 1) v |= static_cast<uint32_t>(bytes[i + 1]) << 8;
    if (n > 2) v |= bytes[i + 2];
    for (size_t k = 0; k < 4; ++k) out.push_back(k <= n ? kBase64[(v >> (18 - 6 * k)) & 63] : '=');
  }
  return out;
}

std::vector<uint8_t> base64Decode(const std::string& text) {
  if (text.size() % 4 != 0) throw CodecError("base64 text of " + std::to_string(text.size()) + " characters (not a multiple of 4)");
  std::vector<uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    uint32_t v = 0;
    int pad = 0;
    for (size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      const bool last = i + 4 == text.size();
      if (c == '=' && last && k >= 2 && (k == 3 || text[i + 3] == '=')) {
        ++pad;
        v <<= 6;
        continue;
      }
      const int d = base64Value(c);
      if (d < 0 || pad > 0) throw CodecError("base64 text has a bad character at " + std::to_string(i + k));
      v = (v << 6) | static_cast<uint32_t>(d);
    }
    out.push_back(static_cast<uint8_t>(v >> 16));
    if (pad < 2) out.push_back(static_cast<uint8_t>(v >> 8));
    if (pad < 1) out.push_back(static_cast<uint8_t>(v));
  }
  return out;
}

}  // namespace rgbd
